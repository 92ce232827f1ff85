// TrialPicture (see trial_picture.hpp): the table view on the left, drawn in the colours of
// the overhead renderer (systems/vision), and the text panels on the right, in the project's
// Hershey Simplex with anti-aliasing.
#include "trial_picture.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "selfsim/vision/overhead_renderer.hpp"

namespace selfsim::inference_plugin {

namespace {

// The overhead renderer's background, table and skin; the robot's grey-blue.
const cv::Scalar kBackground(45, 45, 45);
const cv::Scalar kTable(112, 122, 112);
const cv::Scalar kGrid(102, 111, 102);
const cv::Scalar kTableEdge(135, 145, 135);
const cv::Scalar kSkin(140, 175, 225);
const cv::Scalar kPanel(32, 32, 32);
const cv::Scalar kRule(70, 70, 70);
const cv::Scalar kText(235, 235, 235);
const cv::Scalar kDim(165, 165, 165);
const cv::Scalar kHeader(150, 190, 205);
const cv::Scalar kShadow(20, 20, 20);
const cv::Scalar kAxis(200, 60, 220);   // magenta: the Movement Axis and the recognised motion
const cv::Scalar kLock(225, 225, 225);  // padlocks and the lines from a lock to what it locks
const cv::Scalar kReach(200, 180, 160);
const cv::Scalar kMet(60, 185, 60);
const cv::Scalar kNotMet(50, 50, 215);
const cv::Scalar kPending(110, 110, 110);
const cv::Scalar kHelp(40, 190, 255);  // amber: the help decided
const cv::Scalar kBar(120, 120, 120);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kObjectRadius = 0.025;  // m: a button's cap (configs/worlds/buttons.yaml)
constexpr double kPixelLimit = 1.0e5;    // projected points beyond this are pulled in

bool finite(const Eigen::Vector3d& p) { return p.allFinite(); }

std::string format(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

// Hershey fonts have ASCII only.
std::string ascii(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    if (static_cast<unsigned char>(c) >= 0x80 || (c != ' ' && !std::isprint(static_cast<unsigned char>(c)))) c = '?';
  }
  return out;
}

cv::Point to_point(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(std::clamp(p.x, -kPixelLimit, kPixelLimit))),
          static_cast<int>(std::lround(std::clamp(p.y, -kPixelLimit, kPixelLimit)))};
}

cv::Scalar mix(const cv::Scalar& a, const cv::Scalar& b, double t) { return a * (1.0 - t) + b * t; }

int text_width(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline).width;
}

// `text` cut (with "...") to fit `width` pixels.
std::string fit(const std::string& text, double scale, int thickness, int width) {
  std::string s = ascii(text);
  if (text_width(s, scale, thickness) <= width) return s;
  while (!s.empty() && text_width(s + "...", scale, thickness) > width) s.pop_back();
  return s + "...";
}

// Words of `text` in lines of at most `width` pixels (a word longer than a line is cut).
std::vector<std::string> wrap(const std::string& text, double scale, int thickness, int width) {
  std::vector<std::string> lines;
  std::string line, word;
  const std::string s = ascii(text) + " ";
  for (char c : s) {
    if (c != ' ' && c != '\n') {
      word += c;
      continue;
    }
    if (!word.empty()) {
      const std::string candidate = line.empty() ? word : line + " " + word;
      if (text_width(candidate, scale, thickness) <= width || line.empty()) {
        line = candidate;
      } else {
        lines.push_back(line);
        line = word;
      }
      word.clear();
    }
    if (c == '\n' && !line.empty()) {
      lines.push_back(line);
      line.clear();
    }
  }
  if (!line.empty()) lines.push_back(line);
  for (auto& l : lines) l = fit(l, scale, thickness, width);
  return lines;
}

// Text with a dark outline, readable on the table and on the lit caps.
void outlined_text(cv::Mat& image, const std::string& text, cv::Point origin, double scale, const cv::Scalar& colour,
                   int thickness = 1) {
  cv::putText(image, ascii(text), origin, kFont, scale, kShadow, thickness + 2, cv::LINE_AA);
  cv::putText(image, ascii(text), origin, kFont, scale, colour, thickness, cv::LINE_AA);
}

void dashed_line(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, int thickness, double dash,
                 double gap) {
  const auto pull_in = [](cv::Point2d p) {
    return cv::Point2d(std::clamp(p.x, -kPixelLimit, kPixelLimit), std::clamp(p.y, -kPixelLimit, kPixelLimit));
  };
  a = pull_in(a);
  b = pull_in(b);
  const cv::Point2d d = b - a;
  const double length = std::hypot(d.x, d.y);
  if (!(length > 0.0) || !std::isfinite(length)) return;
  const cv::Point2d u = d / length;
  for (double s = 0.0; s < length; s += dash + gap) {
    const double e = std::min(length, s + dash);
    cv::line(image, to_point(a + u * s), to_point(a + u * e), colour, thickness, cv::LINE_AA);
  }
}

void dashed_circle(cv::Mat& image, cv::Point2d centre, double radius, const cv::Scalar& colour, int thickness,
                   double dash) {
  const double circumference = 2.0 * std::numbers::pi * radius;
  const int dashes = std::clamp(static_cast<int>(circumference / (2.0 * dash)), 8, 2000);
  for (int i = 0; i < dashes; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / dashes;
    const double a1 = a0 + std::numbers::pi / dashes;
    std::vector<cv::Point> arc;
    for (int j = 0; j <= 4; ++j) {
      const double a = a0 + (a1 - a0) * j / 4.0;
      arc.push_back(to_point(centre + cv::Point2d(std::cos(a), std::sin(a)) * radius));
    }
    cv::polylines(image, arc, false, colour, thickness, cv::LINE_AA);
  }
}

// A filled disc blended over the image (a lit cap's halo).
void blended_disc(cv::Mat& image, cv::Point centre, int radius, const cv::Scalar& colour, double alpha) {
  const cv::Rect box = cv::Rect(centre.x - radius - 1, centre.y - radius - 1, 2 * radius + 3, 2 * radius + 3) &
                       cv::Rect(0, 0, image.cols, image.rows);
  if (box.empty()) return;
  cv::Mat roi = image(box);
  cv::Mat overlay = roi.clone();
  cv::circle(overlay, centre - box.tl(), radius, colour, cv::FILLED, cv::LINE_AA);
  cv::addWeighted(overlay, alpha, roi, 1.0 - alpha, 0.0, roi);
}

// A padlock of height about 2 * u centred at `c`.
void padlock(cv::Mat& image, cv::Point c, double u, const cv::Scalar& colour) {
  const int w = std::max(3, static_cast<int>(std::lround(0.8 * u)));
  const int h = std::max(3, static_cast<int>(std::lround(0.65 * u)));
  const cv::Point body_tl(c.x - w, c.y - h / 3), body_br(c.x + w, c.y + h);
  const cv::Size shackle(std::max(2, static_cast<int>(std::lround(0.55 * u))),
                         std::max(2, static_cast<int>(std::lround(0.7 * u))));
  const int t = std::max(1, static_cast<int>(std::lround(0.28 * u)));
  cv::ellipse(image, {c.x, c.y - h / 3}, shackle, 0, 180, 360, kShadow, t + 2, cv::LINE_AA);
  cv::rectangle(image, body_tl - cv::Point(1, 1), body_br + cv::Point(1, 1), kShadow, cv::FILLED, cv::LINE_AA);
  cv::ellipse(image, {c.x, c.y - h / 3}, shackle, 0, 180, 360, colour, t, cv::LINE_AA);
  cv::rectangle(image, body_tl, body_br, colour, cv::FILLED, cv::LINE_AA);
  cv::circle(image, {c.x, c.y + h / 3}, std::max(1, h / 4), kShadow, cv::FILLED, cv::LINE_AA);
}

// The right-hand panels: a cursor going down the panel's column.
class Panel {
 public:
  Panel(cv::Mat& image, int x0, int x1, double k) : image_(image), x0_(x0), x1_(x1), k_(k), y_(px(14)) {}

  int px(double v) const { return std::max(1, static_cast<int>(std::lround(v * k_))); }
  // Bold strokes: 2 pixels, 1 in small pictures (where 2 would fill the letters).
  int bold() const { return k_ >= 0.7 ? 2 : 1; }
  int width() const { return x1_ - x0_; }
  // Whether `h` more pixels fit above the panel's bottom.
  bool room(int h) const { return y_ + h <= image_.rows - px(6); }
  void skip(double v) { y_ += px(v); }

  // A line of text; false (nothing drawn) when it no longer fits.
  bool text(const std::string& s, double scale, const cv::Scalar& colour, int thickness = 1, int indent = 0) {
    const int h = line_height(scale, thickness);
    if (!room(h)) return false;
    const double sc = scale * k_;
    if (thickness > 1) thickness = bold();
    cv::putText(image_, fit(s, sc, thickness, width() - px(indent)), {x0_ + px(indent), y_ + h - px(6 * scale)}, kFont,
                sc, colour, thickness, cv::LINE_AA);
    y_ += h;
    return true;
  }

  void wrapped(const std::string& s, double scale, const cv::Scalar& colour, int indent = 0) {
    for (const auto& line : wrap(s, scale * k_, 1, width() - px(indent))) {
      if (!text(line, scale, colour, 1, indent)) return;
    }
  }

  // A section's title and a rule under it.
  bool header(const std::string& s) {
    y_ += px(8);
    if (!room(line_height(0.45, 1) + px(24))) return false;
    text(s, 0.45, kHeader);
    cv::line(image_, {x0_, y_}, {x1_, y_}, kRule, 1);
    y_ += px(5);
    return true;
  }

  // label | bar of `share` of the bar column | value.
  void bar(const std::string& label, double share, const std::string& value, const cv::Scalar& colour,
           const cv::Scalar& text_colour) {
    const int h = px(20);
    if (!room(h)) return;
    const int label_w = px(120), value_w = px(70);
    const double sc = 0.5 * k_;
    const int base = y_ + h - px(6);
    cv::putText(image_, fit(label, sc, 1, label_w - px(8)), {x0_ + px(10), base}, kFont, sc, text_colour, 1,
                cv::LINE_AA);
    const int bx0 = x0_ + label_w, bx1 = x1_ - value_w;
    cv::rectangle(image_, {bx0, y_ + px(4)}, {bx1, y_ + h - px(3)}, cv::Scalar(50, 50, 50), cv::FILLED);
    const double s = std::isfinite(share) ? std::clamp(share, 0.0, 1.0) : 0.0;
    const int filled = static_cast<int>(std::lround(s * (bx1 - bx0)));
    if (filled > 0) cv::rectangle(image_, {bx0, y_ + px(4)}, {bx0 + filled, y_ + h - px(3)}, colour, cv::FILLED);
    const std::string v = fit(value, sc, 1, value_w - px(8));
    cv::putText(image_, v, {x1_ - text_width(v, sc, 1), base}, kFont, sc, text_colour, 1, cv::LINE_AA);
    y_ += h;
  }

  // Left text and right-aligned text on one line.
  void pair(const std::string& left, const std::string& right, const cv::Scalar& colour, int indent) {
    const int h = line_height(0.5, 1);
    if (!room(h)) return;
    const double sc = 0.5 * k_;
    const std::string r = fit(right, sc, 1, width() / 3);
    const int rw = text_width(r, sc, 1);
    const int base = y_ + h - px(3);
    cv::putText(image_, fit(left, sc, 1, width() - px(indent) - rw - px(12)), {x0_ + px(indent), base}, kFont, sc,
                colour, 1, cv::LINE_AA);
    cv::putText(image_, r, {x1_ - rw, base}, kFont, sc, colour, 1, cv::LINE_AA);
    y_ += h;
  }

  // A filled badge with `label` in white, after `prefix` on the same line.
  void badge(const std::string& prefix, const std::string& label, const cv::Scalar& fill) {
    const double sc = 0.5 * k_, bsc = 0.55 * k_;
    const int h = px(28);
    if (!room(h)) return;
    const std::string p = fit(prefix, sc, 1, width() / 2);
    const int base = y_ + h - px(9);
    cv::putText(image_, p, {x0_, base}, kFont, sc, kText, 1, cv::LINE_AA);
    const int bx = x0_ + text_width(p, sc, 1) + px(12);
    const int bw = text_width(label, bsc, bold()) + px(16);
    cv::rectangle(image_, {bx, y_ + px(3)}, {std::min(x1_, bx + bw), y_ + h - px(2)}, fill, cv::FILLED, cv::LINE_AA);
    cv::putText(image_, label, {bx + px(8), base}, kFont, bsc, cv::Scalar(255, 255, 255), bold(), cv::LINE_AA);
    y_ += h;
  }

  // Large letters scaled down to fit the panel's width.
  void large(const std::string& s, const cv::Scalar& colour) {
    const std::string a = ascii(s);
    double sc = 0.95 * k_;
    const int w = text_width(a, sc, bold());
    if (w > width()) sc *= static_cast<double>(width()) / w;
    int baseline = 0;
    const int h = cv::getTextSize(a, kFont, sc, bold(), &baseline).height + px(14);
    if (!room(h)) return;
    cv::putText(image_, a, {x0_, y_ + h - px(7)}, kFont, sc, colour, bold(), cv::LINE_AA);
    y_ += h;
  }

 private:
  int line_height(double scale, int thickness) const { return px(22 * scale / 0.5) + (thickness > 1 ? px(4) : 0); }

  cv::Mat& image_;
  int x0_, x1_;
  double k_;
  int y_;
};

std::string display_strategy(const std::string& strategy) {
  std::string s = strategy;
  for (char& c : s) c = c == '_' ? ' ' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

TrialPicture::TrialPicture(int width, int height, double x_min, double x_max)
    : width_(std::max(width, 1)), height_(std::max(height, 1)), x_min_(x_min), x_max_(x_max) {
  if (!(x_max_ > x_min_) || !std::isfinite(x_min_) || !std::isfinite(x_max_)) {
    x_min_ = -0.1;
    x_max_ = 1.0;
  }
}

void TrialPicture::set_table(double x_min, double x_max, double y_min, double y_max) {
  // A table that is not finite, empty, or larger than 20 m is refused (its grid would not end).
  const bool valid = std::isfinite(x_min) && std::isfinite(x_max) && std::isfinite(y_min) && std::isfinite(y_max) &&
                     x_max > x_min && y_max > y_min && x_max - x_min < 20.0 && y_max - y_min < 20.0;
  if (valid) table_ = {x_min, x_max, y_min, y_max};
}

double TrialPicture::ui_scale() const { return std::clamp(std::min(width_ / 1280.0, height_ / 720.0), 0.45, 3.0); }

int TrialPicture::view_width() const { return static_cast<int>(std::lround(width_ * 0.6)); }

double TrialPicture::metres_to_pixels() const {
  const double margin = 2.0 * 16.0 * ui_scale();
  const double y_half = std::max({std::abs(table_[2]), std::abs(table_[3]), 0.05}) + 0.04;
  return std::max(1e-6, std::min((height_ - margin) / (x_max_ - x_min_), (view_width() - margin) / (2.0 * y_half)));
}

cv::Point2d TrialPicture::to_pixel(const Eigen::Vector3d& p) const {
  const double s = metres_to_pixels();
  const double bottom = (height_ + (x_max_ - x_min_) * s) / 2.0;
  return {view_width() / 2.0 - p.y() * s, bottom - (p.x() - x_min_) * s};
}

cv::Mat TrialPicture::draw(const TrialScene& scene) const {
  cv::Mat image(height_, width_, CV_8UC3, kPanel);
  const int vw = view_width();
  cv::Mat view = image(cv::Rect(0, 0, vw, height_));
  view.setTo(kBackground);
  const double k = ui_scale(), s = metres_to_pixels();
  const auto px = [k](double v) { return std::max(1, static_cast<int>(std::lround(v * k))); };
  const auto at = [this](const Eigen::Vector3d& p) { return to_point(to_pixel(p)); };
  const auto at_xy = [this](double x, double y) { return to_point(to_pixel(Eigen::Vector3d(x, y, 0.0))); };

  // The table and a 10 cm grid on it.
  const auto [tx0, tx1, ty0, ty1] = table_;
  cv::rectangle(view, at_xy(tx1, ty1), at_xy(tx0, ty0), kTable, cv::FILLED);
  for (double x = std::ceil(tx0 * 10.0 - 1e-9) / 10.0; x <= tx1 + 1e-9; x += 0.1)
    cv::line(view, at_xy(x, ty0), at_xy(x, ty1), kGrid, 1);
  for (double y = std::ceil(ty0 * 10.0 - 1e-9) / 10.0; y <= ty1 + 1e-9; y += 0.1)
    cv::line(view, at_xy(tx0, y), at_xy(tx1, y), kGrid, 1);
  cv::rectangle(view, at_xy(tx1, ty1), at_xy(tx0, ty0), kTableEdge, 1);
  {
    const std::string person = "person's side";
    const double sc = 0.45 * k;
    const cv::Point p = at_xy(tx1, 0.0);
    cv::putText(view, person, {p.x - text_width(person, sc, 1) / 2, p.y - px(7)}, kFont, sc, kDim, 1, cv::LINE_AA);
  }

  // The robot: its reach, its base and its frame (x up, y left).
  if (finite(scene.robot_base)) {
    const cv::Point2d base = to_pixel(scene.robot_base);
    if (std::isfinite(scene.robot_reach) && scene.robot_reach > 0.0) {
      const double r = std::min(scene.robot_reach * s, kPixelLimit);
      dashed_circle(view, base, r, kReach, px(2), px(9));
      // Labelled just inside the circle, up and to the robot's left, kept in the view.
      const std::string label = "reach " + format("%.2f m", scene.robot_reach);
      const double sc = 0.45 * k;
      const double a = std::numbers::pi * 0.75;
      const cv::Point2d l = base + cv::Point2d(std::cos(a), -std::sin(a)) * r;
      const int w = text_width(label, sc, 1);
      const cv::Point at_circle = to_point(l);
      const cv::Point origin(std::clamp(at_circle.x + px(12), px(8), std::max(px(8), vw - w - px(8))),
                             std::clamp(at_circle.y - px(6), px(50), std::max(px(50), height_ - px(40))));
      outlined_text(view, label, origin, sc, kReach);
    }
    const cv::Point b = to_point(base);
    const int body = std::max(4, static_cast<int>(std::lround(0.05 * s)));
    cv::circle(view, b, body, vision::robot_colour(0.3), cv::FILLED, cv::LINE_AA);
    const int arrow = std::max(12, static_cast<int>(std::lround(0.09 * s)));
    cv::arrowedLine(view, b, b + cv::Point(0, -arrow), kText, px(2), cv::LINE_AA, 0, 0.25);
    cv::arrowedLine(view, b, b + cv::Point(-arrow, 0), kText, px(2), cv::LINE_AA, 0, 0.25);
    outlined_text(view, "x", b + cv::Point(px(5), -arrow + px(4)), 0.45 * k, kText);
    outlined_text(view, "y", b + cv::Point(-arrow - px(2), px(16)), 0.45 * k, kText);
    outlined_text(view, "Leo", b + cv::Point(body + px(6), body / 2 + px(6)), 0.55 * k, kText);
  }

  // The objects: locks' lines first, then the caps, then padlocks and labels on top.
  const int radius = std::max(4, static_cast<int>(std::lround(kObjectRadius * s)));
  const auto find = [&scene](const std::string& id) -> const TrialScene::Object* {
    for (const auto& o : scene.objects)
      if (o.id == id && finite(o.position)) return &o;
    return nullptr;
  };
  for (const auto& o : scene.objects) {
    if (o.locks.empty() || !finite(o.position)) continue;
    const auto* target = find(o.locks);
    if (target == nullptr) continue;
    const cv::Point2d a = to_pixel(o.position), b = to_pixel(target->position);
    const cv::Point2d d = b - a;
    const double length = std::hypot(d.x, d.y);
    if (!(length > 2.6 * radius)) continue;
    const cv::Point2d u = d / length;
    const cv::Point2d from = a + u * (radius * 1.3), to = b - u * (radius * 1.45);
    dashed_line(view, from, to, kLock, px(2), px(6), px(4));
    const cv::Point2d n(-u.y, u.x);
    const double head = px(8);
    const std::vector<cv::Point> tip{to_point(to), to_point(to - u * head + n * head * 0.55),
                                     to_point(to - u * head - n * head * 0.55)};
    cv::fillConvexPoly(view, tip, kLock, cv::LINE_AA);
  }
  for (const auto& o : scene.objects) {
    if (!finite(o.position)) continue;
    const cv::Point c = at(o.position);
    const cv::Scalar colour = vision::button_colour(o.colour, o.lit);
    if (o.lit) {
      blended_disc(view, c, static_cast<int>(radius * 2.1), colour, 0.18);
      blended_disc(view, c, static_cast<int>(radius * 1.55), colour, 0.3);
      cv::circle(view, c, radius, colour, cv::FILLED, cv::LINE_AA);
      cv::circle(view, c, radius, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      cv::circle(view, c - cv::Point(radius / 3, radius / 3), std::max(1, radius / 4),
                 mix(colour, cv::Scalar(255, 255, 255), 0.6), cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(view, c, radius, colour, cv::FILLED, cv::LINE_AA);
      cv::circle(view, c, radius, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    }
  }
  for (const auto& o : scene.objects) {
    if (!finite(o.position)) continue;
    const cv::Point c = at(o.position);
    if (o.locked) {
      // A hatched ring (seen around a hand over the cap too) and a padlock at its right.
      const double r0 = radius + px(2), r1 = radius + px(6);
      cv::circle(view, c, static_cast<int>(std::lround(r1)), kLock, 1, cv::LINE_AA);
      for (int i = 0; i < 18; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 18.0, b = a + 0.35;
        cv::line(view, to_point(cv::Point2d(c) + cv::Point2d(std::cos(a), std::sin(a)) * r0),
                 to_point(cv::Point2d(c) + cv::Point2d(std::cos(b), std::sin(b)) * r1), kLock, 1, cv::LINE_AA);
      }
      const double u = std::max(5.0, 0.6 * radius);
      padlock(view, c + cv::Point(static_cast<int>(std::lround(r1 + u + px(2))), 0), u, kLock);
    }
    const std::string label = o.id + (o.lit ? " (on)" : "");
    const double sc = 0.45 * k;
    outlined_text(view, label, {c.x - text_width(label, sc, 1) / 2, c.y + radius + px(17)}, sc, kText);
  }

  // The person's hand over the chunk, older parts fainter, and the chunk's Movement Axis.
  std::vector<cv::Point> path;
  for (const auto& p : scene.hand_path)
    if (finite(p)) path.push_back(at(p));
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double age = static_cast<double>(i) / static_cast<double>(path.size() - 1);  // 0 oldest .. 1 newest
    cv::line(view, path[i - 1], path[i], mix(kTable, kSkin, 0.25 + 0.75 * age), px(1.5 + 2.0 * age), cv::LINE_AA);
  }
  if (scene.movement_axis && finite(scene.movement_axis->first) && finite(scene.movement_axis->second)) {
    const cv::Point a = at(scene.movement_axis->first), b = at(scene.movement_axis->second);
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (length > 1.0) {
      const double tip = std::min(0.35, px(18) / length);
      cv::arrowedLine(view, a, b, kShadow, px(6), cv::LINE_AA, 0, tip);
      cv::arrowedLine(view, a, b, kAxis, px(4), cv::LINE_AA, 0, tip);
      cv::circle(view, a, px(4), kAxis, cv::FILLED, cv::LINE_AA);
    }
  }
  if (scene.human_hand && finite(*scene.human_hand)) {
    const cv::Point h = at(*scene.human_hand);
    cv::circle(view, h, px(10), kShadow, px(4), cv::LINE_AA);
    cv::circle(view, h, px(10), kSkin, px(2), cv::LINE_AA);
    cv::drawMarker(view, h, kSkin, cv::MARKER_CROSS, px(10), px(2), cv::LINE_AA);
    outlined_text(view, "hand", h + cv::Point(px(14), -px(12)), 0.5 * k, kSkin);
  }
  if (scene.robot_hand && finite(*scene.robot_hand)) {
    const cv::Point h = at(*scene.robot_hand);
    cv::drawMarker(view, h, kShadow, cv::MARKER_DIAMOND, px(16), px(4), cv::LINE_AA);
    cv::drawMarker(view, h, vision::robot_colour(0.5), cv::MARKER_DIAMOND, px(16), px(2), cv::LINE_AA);
    outlined_text(view, "Leo's hand", h + cv::Point(px(12), px(5)), 0.45 * k, kText);
  }

  // The legend along the top, the scale bar at the bottom right.
  {
    const double sc = 0.45 * k;
    int x = px(12);
    const int y = px(22);
    const auto item = [&](const std::string& text) {
      cv::putText(view, text, {x, y + px(4)}, kFont, sc, kDim, 1, cv::LINE_AA);
      x += text_width(text, sc, 1) + px(22);
    };
    for (int i = 0; i < 4; ++i)
      cv::line(view, {x + px(7) * i, y}, {x + px(7) * (i + 1), y}, mix(kBackground, kSkin, 0.3 + 0.23 * i),
               px(1.5 + 0.6 * i), cv::LINE_AA);
    x += px(34);
    item("hand path");
    cv::arrowedLine(view, {x, y}, {x + px(28), y}, kAxis, px(4), cv::LINE_AA, 0, 0.4);
    x += px(36);
    item("movement axis");
    dashed_line(view, {static_cast<double>(x), static_cast<double>(y)},
                {static_cast<double>(x + px(28)), static_cast<double>(y)}, kReach, px(2), px(6), px(4));
    x += px(36);
    item("reach");
    padlock(view, {x + px(6), y}, px(7), kLock);
    x += px(18);
    item("locked");
    x -= px(10);
    dashed_line(view, {static_cast<double>(x), static_cast<double>(y)},
                {static_cast<double>(x + px(20)), static_cast<double>(y)}, kLock, px(2), px(5), px(3));
    const std::vector<cv::Point> tip{{x + px(28), y}, {x + px(20), y - px(4)}, {x + px(20), y + px(4)}};
    cv::fillConvexPoly(view, tip, kLock, cv::LINE_AA);
    x += px(36);
    item("locks");
  }
  {
    const int bar = static_cast<int>(std::lround(0.1 * s));
    const int x1 = vw - px(16), x0 = x1 - bar, y = height_ - px(16);
    cv::line(view, {x0, y}, {x1, y}, kText, px(2), cv::LINE_AA);
    cv::line(view, {x0, y - px(5)}, {x0, y + px(5)}, kText, px(2), cv::LINE_AA);
    cv::line(view, {x1, y - px(5)}, {x1, y + px(5)}, kText, px(2), cv::LINE_AA);
    const std::string label = "10 cm";
    const double sc = 0.45 * k;
    cv::putText(view, label, {(x0 + x1 - text_width(label, sc, 1)) / 2, y - px(8)}, kFont, sc, kText, 1, cv::LINE_AA);
  }
  cv::line(image, {vw, 0}, {vw, height_ - 1}, kRule, 1);

  // The text panels.
  Panel panel(image, vw + px(20), width_ - px(18), k);
  {
    const std::string title = (scene.trial == 0 ? std::string("no trial") : "trial " + std::to_string(scene.trial)) +
                              "   t = " + format("%.2f s", scene.t);
    panel.text(title, 0.8, kText, 2);
    std::string chunk = "chunk " + std::to_string(scene.chunk);
    const bool span =
        std::isfinite(scene.chunk_start) && std::isfinite(scene.chunk_end) && scene.chunk_end > scene.chunk_start;
    if (span) chunk += ":  " + format("%.2f", scene.chunk_start) + " - " + format("%.2f s", scene.chunk_end);
    if (span || scene.chunk != 0) panel.text(chunk, 0.5, kDim);
  }

  if (panel.header("MOTION")) {
    panel.text(scene.motion.empty() ? std::string("none recognised") : scene.motion, 0.6,
               scene.motion.empty() ? kDim : kAxis, 2);
    const std::size_t n = std::min<std::size_t>(scene.scores.size(), 5);
    double top = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(scene.scores[i].second)) top = std::max(top, std::abs(scene.scores[i].second));
    for (std::size_t i = 0; i < n; ++i) {
      const auto& [name, value] = scene.scores[i];
      const bool best = i == 0;
      panel.bar(name, top > 0.0 ? std::abs(value) / top : 0.0, format("%.3f", value), best ? kAxis : kBar,
                best ? kText : kDim);
    }
    if (n > 1 && std::isfinite(scene.scores[0].second) && std::isfinite(scene.scores[n - 1].second)) {
      panel.text(
          scene.scores[0].second < scene.scores[n - 1].second ? "scores: distances, best first" : "scores: best first",
          0.42, kDim, 1, 10);
    }
    if (scene.observations > 0 || scene.votes > 0)
      panel.text("votes " + std::to_string(scene.votes) + " of " + std::to_string(scene.observations) + " observations",
                 0.5, kText);
  }

  if (panel.header("CANDIDATE ACTIONS (fit)")) {
    if (scene.candidates.empty()) panel.text("none", 0.5, kDim, 1, 10);
    for (std::size_t i = 0; i < scene.candidates.size() && i < 4; ++i) {
      const auto& c = scene.candidates[i];
      const std::string name = c.segment + (c.parameters.empty() ? "" : "(" + c.parameters + ")");
      const std::string fit_cm = std::isfinite(c.fit) ? format("%.1f cm", c.fit * 100.0) : std::string("-");
      panel.pair((i == 0 ? "> " : "  ") + name, fit_cm, i == 0 ? kText : kDim, 10);
    }
    if (scene.candidates.size() > 4)
      panel.text("+ " + std::to_string(scene.candidates.size() - 4) + " more", 0.42, kDim, 1, 10);
  }

  if (panel.header("INFERRED")) {
    if (scene.segment.empty()) {
      panel.text("no segment", 0.5, kDim, 1, 10);
    } else {
      panel.text(scene.segment, 0.55, kText, 1, 10);
      if (!scene.parameters.empty()) panel.wrapped(scene.parameters, 0.5, kDim, 10);
    }
  }

  if (panel.header("GOAL IN THE SIMULATION CONTEXT")) {
    const std::string goal = scene.goal.empty() ? std::string("none") : scene.goal;
    if (!scene.goal_met && scene.goal.empty())
      panel.text("none", 0.5, kDim, 1, 10);
    else if (!scene.goal_met)
      panel.badge(goal, "NOT EVALUATED", kPending);
    else if (*scene.goal_met)
      panel.badge(goal, "MET", kMet);
    else
      panel.badge(goal, "NOT MET", kNotMet);
    if (!scene.unmet.empty()) {
      std::string unmet = "unmet: ";
      for (std::size_t i = 0; i < scene.unmet.size(); ++i) unmet += (i ? ", " : "") + scene.unmet[i];
      panel.wrapped(unmet, 0.5, cv::Scalar(120, 120, 245), 10);
    }
  }

  if (panel.header("HELP")) {
    if (scene.strategy.empty()) {
      panel.text("not decided yet", 0.5, kDim, 1, 10);
    } else {
      panel.skip(4);
      panel.large(display_strategy(scene.strategy), scene.strategy == "acknowledge" ? kMet : kHelp);
      if (!scene.reason.empty()) panel.wrapped(scene.reason, 0.5, kText);
    }
  }
  return image;
}

}  // namespace selfsim::inference_plugin
