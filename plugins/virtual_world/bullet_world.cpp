#include "bullet_world.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "selfsim/guard/convex_hull.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::world {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Roll, pitch, yaw in URDF's convention (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

nlohmann::json shape_json(const guard::ObjectShape& shape) {
  if (const auto* box = std::get_if<robot::Box>(&shape)) return {{"shape", "box"}, {"size", vec(box->size)}};
  if (const auto* cyl = std::get_if<robot::Cylinder>(&shape)) {
    return {{"shape", "cylinder"}, {"radius", cyl->radius}, {"length", cyl->length}};
  }
  if (const auto* sphere = std::get_if<robot::Sphere>(&shape)) return {{"shape", "sphere"}, {"radius", sphere->radius}};
  return {{"shape", "convex_mesh"}, {"points", std::get<guard::ConvexMesh>(shape).points.size()}};
}

guard::ObjectShape to_object_shape(const PartShape& shape) {
  return std::visit([](const auto& s) -> guard::ObjectShape { return s; }, shape);
}

// Checks the robot's initial joints against the model; one located sentence per problem.
Eigen::VectorXd initial_configuration(const WorldFile& file, const robot::RobotModel& model,
                                      std::vector<std::string>& problems) {
  Eigen::VectorXd q = model.neutral_configuration();
  const std::vector<std::string> names = model.dof_names();
  for (const auto& j : file.robot_initial) {
    const auto dof = model.find_dof(j.joint);
    if (!dof) {
      std::string sentence = j.where.str() + ": ";
      if (auto joint = model.find_joint(j.joint)) {
        const robot::Joint& info = model.joints()[*joint];
        sentence += "joint '" + j.joint + "' of robot '" + model.name() + "' is " +
                    (info.mimic ? "a mimic joint (it follows its leader)" : "fixed") + " and cannot be set";
      } else {
        sentence += "robot '" + model.name() + "' has no joint '" + j.joint + "'";
        if (auto near = nearest_name(j.joint, names)) sentence += " (did you mean '" + *near + "'?)";
      }
      problems.push_back(sentence);
      continue;
    }
    const double lo = model.lower_limits()[static_cast<Eigen::Index>(*dof)];
    const double hi = model.upper_limits()[static_cast<Eigen::Index>(*dof)];
    if (j.value < lo - 1e-9 || j.value > hi + 1e-9) {
      problems.push_back(j.where.str() + ": the initial position " + std::to_string(j.value) + " of joint '" + j.joint +
                         "' is outside its limits [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      continue;
    }
    q[static_cast<Eigen::Index>(*dof)] = j.value;
  }
  return q;
}

}  // namespace

BulletWorld::BulletWorld(WorldFile file, std::shared_ptr<const robot::RobotModel> model)
    : file_(std::move(file)),
      model_(std::move(model)),
      scene_(file_, model_.get()),
      logic_(file_.buttons),
      doors_(file_.doors) {
  std::vector<std::string> problems = scene_.world_overlaps(kOverlapTolerance);
  if (model_) {
    requested_q_ = initial_configuration(file_, *model_, problems);
    model_->forward_kinematics(requested_q_, link_poses_);
    scene_.place_robot(link_poses_);
    for (const auto& sentence : scene_.robot_overlaps(kOverlapTolerance)) {
      problems.push_back(file_.robot_where.str() + ": at the robot's initial pose, " + sentence);
    }
    state_.robot_joints = requested_q_;
    build_robot_bodies();
  }
  if (!problems.empty()) {
    std::string text;
    for (const auto& p : problems) text += (text.empty() ? "" : "\n") + p;
    throw WorldError(text);
  }
  for (const auto& part : file_.human) {
    human_requested_.push_back(part.pose);
    state_.human.push_back(HumanPartState{part.name, part.pose});
  }
  for (std::size_t b = 0; b < file_.buttons.size(); ++b) {
    const ButtonSpec& s = file_.buttons[b];
    ButtonState bs;
    bs.id = s.id;
    bs.color = s.color;
    bs.top = s.rest_top();
    bs.radius = s.radius;
    state_.buttons.push_back(bs);
  }
  for (const DoorSpec& s : file_.doors) {
    DoorState ds;
    ds.id = s.id;
    ds.color = s.color;
    ds.closed_position = s.base;
    ds.size = s.size;
    ds.direction = s.direction;
    ds.travel = s.travel;
    ds.open_at = s.open_at;
    state_.doors.push_back(ds);
    door_offset_.push_back(s.offset);
  }
  cap_depth_.assign(file_.buttons.size(), 0.0);
  reach_.reserve(file_.buttons.size());
  push_.reserve(file_.doors.size());
  button_events_.reserve(4 * file_.buttons.size() + 4);
  door_events_.reserve(file_.doors.size());
  refresh_state(0.0);
}

BulletWorld::~BulletWorld() = default;

void BulletWorld::set_robot_joints(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!model_) {
    throw WorldError("the virtual world has no robot (its component has robot: false), so it takes no joints");
  }
  if (q.size() != requested_q_.size()) {
    throw WorldError("robot '" + model_->name() + "' has " + std::to_string(requested_q_.size()) +
                     " joints, but the virtual world was given " + std::to_string(q.size()) + " positions");
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      const std::string& joint = model_->joints()[model_->dof_joints()[static_cast<std::size_t>(i)]].name;
      throw WorldError("the virtual world was given " + std::to_string(q[i]) + " for joint '" + joint + "' of robot '" +
                       model_->name() + "'; positions must be finite");
    }
  }
  requested_q_ = q;
}

void BulletWorld::set_human_part(std::string_view part, const Eigen::Isometry3d& pose) {
  std::size_t k = 0;
  while (k < file_.human.size() && file_.human[k].name != part) ++k;
  if (k == file_.human.size()) {
    const std::vector<std::string> names = human_parts();
    std::string sentence = "the virtual world has no human part '" + std::string(part) + "'";
    if (auto near = nearest_name(part, names)) sentence += " (did you mean '" + *near + "'?)";
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    sentence += names.empty() ? "; its world file " + file_.path + " has no human" : "; its parts are " + list;
    throw WorldError(sentence);
  }
  const Eigen::Matrix3d& R = pose.linear();
  if (!pose.matrix().allFinite()) {
    throw WorldError("the pose given for human part '" + std::string(part) + "' is not finite");
  }
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0) {
    throw WorldError("the pose given for human part '" + std::string(part) +
                     "' is not rigid: its rotation is not a rotation matrix");
  }
  human_requested_[k] = pose;
}

std::vector<std::string> BulletWorld::human_parts() const {
  std::vector<std::string> names;
  for (const auto& p : file_.human) names.push_back(p.name);
  return names;
}

std::vector<guard::WorldObject> BulletWorld::obstacles() const {
  std::vector<guard::WorldObject> out;
  out.reserve(1 + state_.buttons.size() + state_.doors.size() + state_.human.size());
  guard::WorldObject table;
  table.name = "table";
  table.shape = robot::Box{file_.table.size};
  table.pose = Eigen::Isometry3d(Eigen::Translation3d(file_.table.center));
  table.margin = file_.table.margin;
  out.push_back(std::move(table));
  for (std::size_t b = 0; b < file_.buttons.size(); ++b) {
    const ButtonSpec& s = file_.buttons[b];
    const double length = s.height - state_.buttons[b].depth;
    guard::WorldObject o;
    o.name = s.id;
    o.shape = robot::Cylinder{s.radius, length};
    o.pose = Eigen::Isometry3d(Eigen::Translation3d(s.base + Eigen::Vector3d(0, 0, length / 2)));
    o.margin = s.margin;
    out.push_back(std::move(o));
  }
  for (std::size_t d = 0; d < file_.doors.size(); ++d) {
    const DoorState& s = state_.doors[d];
    guard::WorldObject o;
    o.name = s.id;
    o.shape = robot::Box{s.size};
    o.pose = Eigen::Isometry3d(Eigen::Translation3d(s.position + Eigen::Vector3d(0, 0, s.size.z() / 2)));
    o.margin = file_.doors[d].margin;
    out.push_back(std::move(o));
  }
  for (std::size_t k = 0; k < file_.human.size(); ++k) {
    guard::WorldObject o;
    o.name = "human_" + file_.human[k].name;
    o.shape = to_object_shape(file_.human[k].shape);
    o.pose = state_.human[k].pose;
    o.margin = file_.human[k].margin;
    out.push_back(std::move(o));
  }
  return out;
}

void BulletWorld::build_robot_bodies() {
  std::map<const robot::TriangleMesh*, std::vector<Eigen::Vector3d>> hulls;  // a mesh used twice is hulled once
  for (std::size_t l = 0; l < model_->links().size(); ++l) {
    const robot::Link& link = model_->links()[l];
    for (const auto& geometry : link.collisions) {
      guard::WorldObject body;
      body.name = link.name;
      if (const auto* mesh = geometry.mesh()) {
        auto& points = hulls[mesh->mesh.get()];
        if (points.empty()) {
          // The scene has already hulled every mesh (and refused degenerate ones), so this cannot throw.
          points =
              guard::compute_convex_hull(mesh->mesh->vertices, "link '" + link.name + "' mesh " + mesh->uri).vertices;
        }
        body.shape = guard::ConvexMesh{points};
      } else if (const auto* box = std::get_if<robot::Box>(&geometry.shape)) {
        body.shape = *box;
      } else if (const auto* cylinder = std::get_if<robot::Cylinder>(&geometry.shape)) {
        body.shape = *cylinder;
      } else {
        body.shape = std::get<robot::Sphere>(geometry.shape);
      }
      robot_bodies_.push_back(std::move(body));
      body_frames_.push_back({l, geometry.origin});
    }
  }
  place_robot_bodies();
}

void BulletWorld::place_robot_bodies() {
  for (std::size_t i = 0; i < robot_bodies_.size(); ++i) {
    robot_bodies_[i].pose = link_poses_[body_frames_[i].link] * body_frames_[i].origin;
  }
}

Eigen::Vector3d BulletWorld::human_part_top(std::size_t part) const {
  const Eigen::Isometry3d& pose = state_.human.at(part).pose;
  if (const auto* cyl = std::get_if<robot::Cylinder>(&file_.human[part].shape)) {
    const Eigen::Vector3d a = pose * Eigen::Vector3d(0, 0, cyl->length / 2);
    const Eigen::Vector3d b = pose * Eigen::Vector3d(0, 0, -cyl->length / 2);
    return a.z() >= b.z() ? a : b;
  }
  return pose.translation();
}

nlohmann::json BulletWorld::describe() const {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : obstacles()) {
    nlohmann::json j = shape_json(o.shape);
    j["name"] = o.name;
    j["position"] = vec(o.pose.translation());
    j["rpy"] = vec(rpy_of(o.pose.linear()));
    j["margin"] = o.margin;
    objects.push_back(std::move(j));
  }
  nlohmann::json buttons = nlohmann::json::array();
  for (std::size_t i = 0; i < state_.buttons.size(); ++i) {
    const ButtonState& b = state_.buttons[i];
    const ButtonSpec& spec = file_.buttons[i];  // the relations are the world file's, not the interface's
    buttons.push_back({{"id", b.id},
                       {"color", b.color},
                       {"top", vec(b.top)},
                       {"radius", b.radius},
                       {"on", b.on},
                       {"locked", b.locked},
                       {"locks", spec.locks},
                       {"locked_by", spec.locked_by}});
  }
  nlohmann::json doors = nlohmann::json::array();
  for (const DoorState& d : state_.doors) {
    doors.push_back({{"id", d.id},
                     {"color", d.color},
                     {"position", vec(d.position)},
                     {"size", vec(d.size)},
                     {"direction", vec(d.direction)},
                     {"offset", d.offset},
                     {"travel", d.travel},
                     {"open_at", d.open_at},
                     {"open", d.open}});
  }
  nlohmann::json out = {{"file", std::filesystem::path(file_.path).filename().string()},
                        {"description", file_.description},
                        {"objects", std::move(objects)},
                        {"buttons", std::move(buttons)},
                        {"doors", std::move(doors)}};
  if (model_) {
    nlohmann::json joints = nlohmann::json::object();
    const std::vector<std::string> names = model_->dof_names();
    for (std::size_t i = 0; i < names.size(); ++i) joints[names[i]] = state_.robot_joints[static_cast<Eigen::Index>(i)];
    out["robot"] = {{"name", model_->name()}, {"bodies", scene_.robot_body_count()}, {"joints", std::move(joints)}};
  } else {
    out["robot"] = nullptr;
  }
  return out;
}

void BulletWorld::step(double t, std::vector<WorldEvent>& events) {
  if (!announced_) {
    announced_ = true;
    events.push_back({"world_ready", describe()});  // the world as loaded, before anything moves
  }
  if (model_) {
    model_->forward_kinematics(requested_q_, link_poses_);
    scene_.place_robot(link_poses_);
    place_robot_bodies();
  }
  for (std::size_t k = 0; k < human_requested_.size(); ++k) scene_.place_human_part(k, human_requested_[k]);

  button_events_.clear();
  door_events_.clear();
  scene_.measure(reach_, push_);
  logic_.step(reach_, button_events_);
  doors_.step(push_, door_events_);
  for (std::size_t b = 0; b < cap_depth_.size(); ++b) {
    if (logic_.depth(b) == cap_depth_[b]) continue;
    cap_depth_[b] = logic_.depth(b);
    scene_.set_cap_depth(b, cap_depth_[b]);
  }
  for (std::size_t d = 0; d < door_offset_.size(); ++d) {
    if (doors_.offset(d) == door_offset_[d]) continue;
    door_offset_[d] = doors_.offset(d);
    scene_.set_door_offset(d, door_offset_[d]);
  }
  refresh_state(t);
  ++state_.steps;

  const auto& intruders = scene_.intruders();
  auto who = [&](std::ptrdiff_t i, nlohmann::json& payload) {
    const auto& intruder = intruders.at(static_cast<std::size_t>(i));
    payload["by"] = intruder.name;
    payload["agent"] = intruder.robot ? "robot" : "human";
  };
  for (const auto& e : button_events_) {
    const ButtonState& b = state_.buttons[e.button];
    const ButtonSpec& spec = file_.buttons[e.button];
    nlohmann::json payload = {{"button", b.id}};
    switch (e.kind) {
      case ButtonEvent::Kind::Toggled:
        payload["on"] = e.value;
        who(e.by, payload);
        events.push_back({"button_toggled", std::move(payload)});
        break;
      case ButtonEvent::Kind::Blocked:
        payload["locked_by"] = spec.locked_by;
        who(e.by, payload);
        events.push_back({"button_blocked", std::move(payload)});
        break;
      case ButtonEvent::Kind::LockChanged:
        payload["locked"] = e.value;
        payload["lock"] = spec.locked_by;
        events.push_back({"button_lock_changed", std::move(payload)});
        break;
    }
  }
  for (const auto& e : door_events_) {
    nlohmann::json payload = {{"door", state_.doors[e.door].id}};
    who(e.by, payload);
    events.push_back({e.kind == DoorEvent::Kind::Opened ? "door_opened" : "door_closed", std::move(payload)});
  }
}

void BulletWorld::refresh_state(double t) {
  state_.time = t;
  for (std::size_t b = 0; b < state_.buttons.size(); ++b) {
    ButtonState& s = state_.buttons[b];
    s.depth = logic_.depth(b);
    s.on = logic_.on(b);
    s.locked = logic_.locked(b);
  }
  for (std::size_t d = 0; d < state_.doors.size(); ++d) {
    DoorState& s = state_.doors[d];
    s.offset = doors_.offset(d);
    s.position = s.closed_position + s.offset * s.direction;
    s.open = doors_.open(d);
  }
  for (std::size_t k = 0; k < state_.human.size(); ++k) state_.human[k].pose = human_requested_[k];
  if (model_) state_.robot_joints = requested_q_;
}

}  // namespace selfsim::world
