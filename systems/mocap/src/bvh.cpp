#include "selfsim/mocap/bvh.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "selfsim/util/nearest.hpp"

namespace selfsim::mocap {

namespace {

struct Token {
  std::string_view text;
  int line = 0;
  int column = 0;
};

// Splits BVH text into whitespace-separated tokens that remember their line; braces are
// tokens of their own even when written against a word.
class Tokens {
 public:
  Tokens(std::string_view text, std::string source) : source_(std::move(source)) {
    int line = 1;
    int column = 1;
    std::size_t i = 0;
    while (i < text.size()) {
      const char c = text[i];
      if (c == '\n') {
        ++line;
        column = 1;
        ++i;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        ++column;
        ++i;
        continue;
      }
      if (c == '{' || c == '}') {
        tokens_.push_back({text.substr(i, 1), line, column});
        ++column;
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r' && text[j] != '\n' &&
             text[j] != '{' && text[j] != '}') {
        ++j;
      }
      tokens_.push_back({text.substr(i, j - i), line, column});
      column += static_cast<int>(j - i);
      i = j;
    }
    end_line_ = line;
  }

  [[nodiscard]] bool done() const { return next_ >= tokens_.size(); }
  [[nodiscard]] const Token* peek() const { return done() ? nullptr : &tokens_[next_]; }
  const Token& take(const char* expected) {
    if (done()) fail(end_line_, 0, std::string("the file ends where ") + expected + " was expected");
    return tokens_[next_++];
  }
  void expect(std::string_view word) {
    const Token& t = take(std::string(word).c_str());
    if (t.text != word) fail(t, "expected '" + std::string(word) + "', found '" + std::string(t.text) + "'");
  }
  double number(const char* what) {
    const Token& t = take(what);
    double v = 0.0;
    if (!parse_double(t.text, v)) fail(t, std::string(what) + " must be a number, not '" + std::string(t.text) + "'");
    return v;
  }
  std::size_t next_index() const { return next_; }
  const std::vector<Token>& all() const { return tokens_; }
  void seek(std::size_t index) { next_ = index; }

  [[noreturn]] void fail(const Token& t, const std::string& message) const { fail(t.line, t.column, message); }
  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw BvhError(SourceLocation{source_, line, column}, message);
  }
  [[nodiscard]] const std::string& source() const { return source_; }

  static bool parse_double(std::string_view text, double& out) {
    if (text.empty()) return false;
    if (text.front() == '+') text.remove_prefix(1);
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
    return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(out);
  }

 private:
  std::string source_;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  int end_line_ = 1;
};

const std::vector<std::string>& channel_names() {
  static const std::vector<std::string> names = {"Xposition", "Yposition", "Zposition",
                                                 "Xrotation", "Yrotation", "Zrotation"};
  return names;
}

}  // namespace

const char* to_string(BvhChannel channel) { return channel_names()[static_cast<int>(channel)].c_str(); }

std::optional<BvhChannel> channel_from_string(std::string_view name) {
  const auto& names = channel_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (name == names[i]) return static_cast<BvhChannel>(i);
  }
  return std::nullopt;
}

std::string BvhJoint::rotation_order() const {
  std::string order;
  for (BvhChannel c : channels) {
    if (is_rotation(c)) order += to_string(c)[0];
  }
  return order;
}

double units_to_metres(std::string_view unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "inch" || unit == "in") return 0.0254;
  throw Error("unknown length unit '" + std::string(unit) + "'; use m, cm, mm or inch");
}

namespace {

void parse_joint(Tokens& tokens, std::vector<BvhJoint>& joints, std::size_t& channel_count,
                 std::optional<std::size_t> parent, const Token& keyword) {
  BvhJoint joint;
  const Token& name = tokens.take("a joint name");
  if (name.text == "{") tokens.fail(name, "the " + std::string(keyword.text) + " has no name");
  // Some rigs name joints with spaces ("Bip01 L Thigh"): the name is the rest of its line up
  // to the '{', kept exactly as written.
  std::string_view full_name = name.text;
  while (const Token* more = tokens.peek()) {
    if (more->line != name.line || more->text == "{" || more->text == "}") break;
    const Token& word = tokens.take("a joint name");
    full_name = std::string_view(name.text.data(),
                                 static_cast<std::size_t>(word.text.data() + word.text.size() - name.text.data()));
  }
  joint.name = std::string(full_name);
  joint.parent = parent;
  joint.line = keyword.line;
  tokens.expect("{");
  tokens.expect("OFFSET");
  joint.offset.x() = tokens.number("an OFFSET value");
  joint.offset.y() = tokens.number("an OFFSET value");
  joint.offset.z() = tokens.number("an OFFSET value");
  const Token& channels_word = tokens.take("CHANNELS");
  if (channels_word.text != "CHANNELS") {
    tokens.fail(channels_word, "joint '" + joint.name + "' needs CHANNELS after its OFFSET, found '" +
                                   std::string(channels_word.text) + "'");
  }
  const Token& count_token = tokens.take("a channel count");
  double count_value = 0;
  if (!Tokens::parse_double(count_token.text, count_value) || count_value < 0 || count_value > 6 ||
      count_value != std::floor(count_value)) {
    tokens.fail(count_token, "joint '" + joint.name + "' has a channel count of '" + std::string(count_token.text) +
                                 "'; it must be a whole number from 0 to 6");
  }
  const auto count = static_cast<std::size_t>(count_value);
  for (std::size_t i = 0; i < count; ++i) {
    const Token& c = tokens.take("a channel name");
    auto channel = channel_from_string(c.text);
    if (!channel) {
      std::string message = "joint '" + joint.name + "' declares " + std::to_string(count) + " channels, but '" +
                            std::string(c.text) + "' is not a channel name";
      if (c.text == "JOINT" || c.text == "End" || c.text == "}" || c.text == "{") {
        message += " (the channel list is shorter than its count)";
      } else if (auto near = nearest_name(c.text, channel_names())) {
        message += " (did you mean '" + *near + "'?)";
      }
      tokens.fail(c, message);
    }
    joint.channels.push_back(*channel);
  }
  if (const Token* next = tokens.peek(); next && channel_from_string(next->text)) {
    tokens.fail(*next, "joint '" + joint.name + "' declares " + std::to_string(count) +
                           " channels but lists more (the channel list is longer than its count)");
  }
  joint.first_channel = channel_count;
  channel_count += count;
  const std::size_t index = joints.size();
  joints.push_back(joint);
  while (true) {
    const Token& t = tokens.take("'}'");
    if (t.text == "}") return;
    if (t.text == "JOINT") {
      parse_joint(tokens, joints, channel_count, index, t);
    } else if (t.text == "End") {
      tokens.expect("Site");
      tokens.expect("{");
      tokens.expect("OFFSET");
      Eigen::Vector3d end;
      end.x() = tokens.number("an End Site OFFSET value");
      end.y() = tokens.number("an End Site OFFSET value");
      end.z() = tokens.number("an End Site OFFSET value");
      tokens.expect("}");
      joints[index].end_site = end;
    } else {
      tokens.fail(t, "unexpected '" + std::string(t.text) + "' in joint '" + joints[index].name +
                         "' (expected JOINT, End Site or '}')");
    }
  }
}

// Parses HIERARCHY ... Frame Time: T; returns the declared frame count.
std::size_t parse_hierarchy_and_motion_header(Tokens& tokens, BvhClip& clip, std::vector<BvhJoint>& joints,
                                              std::size_t& channel_count, double& frame_time) {
  const Token& first = tokens.take("HIERARCHY");
  if (first.text != "HIERARCHY")
    tokens.fail(first, "a BVH file starts with HIERARCHY, not '" + std::string(first.text) + "'");
  (void)clip;
  bool any_root = false;
  while (true) {
    const Token* t = tokens.peek();
    if (!t) tokens.fail(tokens.all().back().line, 0, "the file has no MOTION section");
    if (t->text == "MOTION") break;
    const Token& root = tokens.take("ROOT");
    if (root.text != "ROOT") {
      tokens.fail(root, "expected ROOT or MOTION, found '" + std::string(root.text) + "'");
    }
    parse_joint(tokens, joints, channel_count, std::nullopt, root);
    any_root = true;
  }
  const Token& motion = tokens.take("MOTION");
  if (!any_root) tokens.fail(motion, "the HIERARCHY has no ROOT joint");
  const Token& frames = tokens.take("Frames:");
  if (frames.text != "Frames:")
    tokens.fail(frames, "expected 'Frames:' after MOTION, found '" + std::string(frames.text) + "'");
  const Token& count_token = tokens.take("a frame count");
  double count = 0;
  if (!Tokens::parse_double(count_token.text, count) || count < 0 || count != std::floor(count)) {
    tokens.fail(count_token, "the frame count must be a whole number, not '" + std::string(count_token.text) + "'");
  }
  tokens.expect("Frame");
  tokens.expect("Time:");
  const Token& time_token = tokens.take("the frame time");
  if (!Tokens::parse_double(time_token.text, frame_time) || !(frame_time > 0)) {
    tokens.fail(time_token,
                "the frame time must be a positive number of seconds, not '" + std::string(time_token.text) + "'");
  }
  return static_cast<std::size_t>(count);
}

}  // namespace

BvhClip BvhClip::parse_header(std::string_view text, const std::string& source) {
  BvhClip clip;
  clip.source_ = source;
  Tokens tokens(text, source);
  (void)parse_hierarchy_and_motion_header(tokens, clip, clip.joints_, clip.channel_count_, clip.frame_time_);
  return clip;
}

BvhClip BvhClip::parse(std::string_view text, const std::string& source) {
  // The hierarchy is read token by token; the frames, most of a file, line by line.
  std::size_t header_end = text.size();
  if (const auto at = text.find("Frame Time:"); at != std::string_view::npos) {
    const auto eol = text.find('\n', at);
    header_end = eol == std::string_view::npos ? text.size() : eol + 1;
  }
  BvhClip clip;
  clip.source_ = source;
  Tokens tokens(text.substr(0, header_end), source);
  const std::size_t declared =
      parse_hierarchy_and_motion_header(tokens, clip, clip.joints_, clip.channel_count_, clip.frame_time_);
  if (const Token* extra = tokens.peek())
    tokens.fail(*extra, "frame values must start on the line after 'Frame Time:'");
  int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(header_end), '\n'));
  clip.values_.reserve(declared * clip.channel_count_);
  std::vector<double> row;
  row.reserve(clip.channel_count_);
  std::string bad;
  std::size_t frames = 0;
  int last_frame_line = line - 1;
  for (std::size_t at = header_end; at < text.size(); ++line) {
    const auto eol = text.find('\n', at);
    const std::string_view current = text.substr(at, (eol == std::string_view::npos ? text.size() : eol) - at);
    at = eol == std::string_view::npos ? text.size() : eol + 1;
    const auto first = current.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) continue;
    const int column = static_cast<int>(first) + 1;
    if (frames >= declared) {
      tokens.fail(line, column, "the file declares " + std::to_string(declared) + " frames but has more");
    }
    const FrameCheck check = clip.read_frame(current, row, &bad);
    if (check != FrameCheck::Ok) {
      std::size_t count = 0;
      for (std::size_t i = first; i < current.size();) {
        const auto end_of_value = current.find_first_of(" \t\r", i);
        ++count;
        if (end_of_value == std::string_view::npos) break;
        i = current.find_first_not_of(" \t\r", end_of_value);
        if (i == std::string_view::npos) break;
      }
      if (count != clip.channel_count_) {
        tokens.fail(line, column,
                    "frame " + std::to_string(frames + 1) + " has " + std::to_string(count) +
                        " values, but the hierarchy declares " + std::to_string(clip.channel_count_) + " channels");
      }
      std::size_t bad_at = first;
      while (bad_at != std::string_view::npos) {  // the first whole value that is the bad one
        const auto end_of_value = current.find_first_of(" \t\r", bad_at);
        if (current.substr(bad_at, end_of_value - bad_at) == bad) break;
        bad_at =
            end_of_value == std::string_view::npos ? end_of_value : current.find_first_not_of(" \t\r", end_of_value);
      }
      tokens.fail(line, bad_at == std::string_view::npos ? column : static_cast<int>(bad_at) + 1,
                  "frame " + std::to_string(frames + 1) + " has '" + bad + "', which is not a finite number");
    }
    clip.values_.insert(clip.values_.end(), row.begin(), row.end());
    last_frame_line = line;
    ++frames;
  }
  if (frames < declared) {
    tokens.fail(last_frame_line, 0,
                "the file declares " + std::to_string(declared) + " frames but has only " + std::to_string(frames) +
                    " (truncated?)");
  }
  return clip;
}

BvhClip BvhClip::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw BvhError(SourceLocation{file.string(), 0, 0}, "cannot open the BVH file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

std::optional<std::size_t> BvhClip::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

std::span<const double> BvhClip::frame(std::size_t index) const {
  if (index >= frame_count()) {
    throw Error("frame " + std::to_string(index) + " is out of range; " + source_ + " has " +
                std::to_string(frame_count()) + " frames");
  }
  return std::span<const double>(values_).subspan(index * channel_count_, channel_count_);
}

FrameCheck BvhClip::read_frame(std::string_view line, std::vector<double>& values, std::string* bad_token) const {
  values.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    double v = 0;
    const std::string_view token = line.substr(i, j - i);
    if (!Tokens::parse_double(token, v)) {
      if (bad_token) *bad_token = std::string(token);
      return FrameCheck::NonNumber;
    }
    values.push_back(v);
    i = j;
  }
  return values.size() == channel_count_ ? FrameCheck::Ok : FrameCheck::WrongCount;
}

std::vector<double> BvhClip::parse_frame(std::string_view line, const SourceLocation& where) const {
  std::vector<double> values;
  values.reserve(channel_count_);
  std::string bad;
  switch (read_frame(line, values, &bad)) {
    case FrameCheck::Ok:
      return values;
    case FrameCheck::NonNumber:
      throw BvhError(where, "frame value '" + bad + "' is not a finite number");
    case FrameCheck::WrongCount:
      throw BvhError(where, "a frame has " + std::to_string(values.size()) + " values, but the hierarchy declares " +
                                std::to_string(channel_count_) + " channels");
  }
  return values;
}

void BvhClip::add_frame(std::span<const double> values) {
  if (values.size() != channel_count_) {
    throw Error("a frame of " + std::to_string(values.size()) + " values does not fit " + source_ + "'s " +
                std::to_string(channel_count_) + " channels");
  }
  values_.insert(values_.end(), values.begin(), values.end());
}

std::size_t BvhClip::add_joint(std::string name, std::optional<std::size_t> parent, const Eigen::Vector3d& offset,
                               std::vector<BvhChannel> channels, std::optional<Eigen::Vector3d> end_site) {
  if (!values_.empty()) throw Error("joints must be added before frames");
  if (parent && *parent >= joints_.size()) throw Error("joint '" + name + "' names a parent that does not exist yet");
  BvhJoint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  joint.channels = std::move(channels);
  joint.first_channel = channel_count_;
  joint.end_site = end_site;
  channel_count_ += joint.channels.size();
  joints_.push_back(std::move(joint));
  return joints_.size() - 1;
}

Eigen::Isometry3d BvhClip::local_transform(std::size_t frame_index, std::size_t joint_index) const {
  return local_transform(frame(frame_index), joint_index);
}

Eigen::Isometry3d BvhClip::local_transform(std::span<const double> values, std::size_t joint_index) const {
  const BvhJoint& joint = joints_.at(joint_index);
  if (values.size() != channel_count_) {
    throw Error("a frame of " + std::to_string(values.size()) + " values was given for the skeleton of " +
                (source_.empty() ? std::string("a clip") : source_) + ", which has " + std::to_string(channel_count_) +
                " channels");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Vector3d position = joint.offset;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  constexpr double kDegrees = M_PI / 180.0;
  for (std::size_t k = 0; k < joint.channels.size(); ++k) {
    const double v = values[joint.first_channel + k];
    switch (joint.channels[k]) {
      case BvhChannel::Xposition:
        position.x() = v;
        break;
      case BvhChannel::Yposition:
        position.y() = v;
        break;
      case BvhChannel::Zposition:
        position.z() = v;
        break;
      case BvhChannel::Xrotation:
        rotation = rotation * Eigen::AngleAxisd(v * kDegrees, Eigen::Vector3d::UnitX());
        break;
      case BvhChannel::Yrotation:
        rotation = rotation * Eigen::AngleAxisd(v * kDegrees, Eigen::Vector3d::UnitY());
        break;
      case BvhChannel::Zrotation:
        rotation = rotation * Eigen::AngleAxisd(v * kDegrees, Eigen::Vector3d::UnitZ());
        break;
    }
  }
  t.translation() = position;
  t.linear() = rotation;
  return t;
}

std::vector<Eigen::Isometry3d> BvhClip::global_transforms(std::size_t frame_index) const {
  return global_transforms(frame(frame_index));
}

std::vector<Eigen::Isometry3d> BvhClip::global_transforms(std::span<const double> values) const {
  std::vector<Eigen::Isometry3d> out(joints_.size());
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Eigen::Isometry3d local = local_transform(values, j);
    out[j] = joints_[j].parent ? out[*joints_[j].parent] * local : local;
  }
  return out;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> BvhClip::root_path_bounds() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  if (joints_.empty() || frame_count() == 0) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (std::size_t f = 0; f < frame_count(); ++f) {
    const Eigen::Vector3d p = local_transform(f, 0).translation();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

namespace {
std::string number_text(double v) {
  char buffer[32];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, ptr);
}
}  // namespace

std::string BvhClip::to_text() const {
  std::string out = "HIERARCHY\n";
  std::vector<std::vector<std::size_t>> children(joints_.size());
  std::vector<std::size_t> roots;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (joints_[j].parent) {
      children[*joints_[j].parent].push_back(j);
    } else {
      roots.push_back(j);
    }
  }
  auto write = [&](auto&& self, std::size_t j, int depth) -> void {
    const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
    const BvhJoint& joint = joints_[j];
    out += indent + (joint.parent ? "JOINT " : "ROOT ") + joint.name + "\n" + indent + "{\n";
    out += indent + "  OFFSET " + number_text(joint.offset.x()) + " " + number_text(joint.offset.y()) + " " +
           number_text(joint.offset.z()) + "\n";
    out += indent + "  CHANNELS " + std::to_string(joint.channels.size());
    for (BvhChannel c : joint.channels) out += std::string(" ") + to_string(c);
    out += "\n";
    for (std::size_t child : children[j]) self(self, child, depth + 1);
    if (joint.end_site) {
      out += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET " + number_text(joint.end_site->x()) +
             " " + number_text(joint.end_site->y()) + " " + number_text(joint.end_site->z()) + "\n" + indent + "  }\n";
    }
    out += indent + "}\n";
  };
  for (std::size_t root : roots) write(write, root, 0);
  out += "MOTION\nFrames: " + std::to_string(frame_count()) + "\nFrame Time: " + number_text(frame_time_) + "\n";
  for (std::size_t f = 0; f < frame_count(); ++f) {
    const auto values = frame(f);
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k) out += ' ';
      out += number_text(values[k]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace selfsim::mocap
