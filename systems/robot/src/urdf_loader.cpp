// RobotModel::load / parse: URDF text -> urdfdom -> RobotModel.
//
// The text is read twice: once with TinyXML (the parser urdfdom itself uses) for what
// urdfdom does not keep: declaration order, the line of each element, and precise
// messages for the common mistakes; then with urdfdom for the model itself. urdfdom
// reports through console_bridge; its messages are captured while it parses and put
// into the error (or logged as warnings if it succeeds).
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "selfsim/log.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {
namespace {

// Collects console_bridge messages (warnings and errors) while alive. console_bridge's
// handler is process-wide, so captures are serialised and the previous handler restored.
class ConsoleCapture {
 public:
  ConsoleCapture() : lock_(mutex()), previous_(console_bridge::getOutputHandler()) {
    console_bridge::useOutputHandler(&handler_);
  }
  ~ConsoleCapture() {
    // useOutputHandler also remembers the handler it replaces (for
    // restorePreviousOutputHandler); setting the old one twice leaves no pointer to ours.
    console_bridge::useOutputHandler(previous_);
    console_bridge::useOutputHandler(previous_);
  }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;

  [[nodiscard]] const std::vector<std::string>& errors() const { return handler_.errors; }
  [[nodiscard]] const std::vector<std::string>& warnings() const { return handler_.warnings; }

 private:
  struct Handler : console_bridge::OutputHandler {
    std::vector<std::string> errors, warnings;
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
        errors.push_back(text);
      } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
        warnings.push_back(text);
      }
    }
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  console_bridge::OutputHandler* previous_;
  Handler handler_;
};

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
  std::string out;
  for (const auto& p : parts) {
    if (!out.empty()) out += separator;
    out += p;
  }
  return out;
}

std::string urdfdom_says(const std::vector<std::string>& messages) {
  if (messages.empty()) return "urdfdom gave no reason";
  return "urdfdom: " + join(messages, "; ");
}

// What TinyXML tells us about the file before urdfdom reads it.
struct XmlIndex {
  std::vector<std::string> link_order;
  std::vector<std::string> joint_order;
  std::map<std::string, int, std::less<>> link_line;
  std::map<std::string, int, std::less<>> joint_line;
};

Eigen::Vector3d to_eigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Isometry3d to_eigen(const urdf::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                     .normalized()
                     .toRotationMatrix();
  out.translation() = to_eigen(pose.position);
  return out;
}

}  // namespace

// Turns one URDF into a RobotModel; a friend of RobotModel.
class UrdfBuilder {
 public:
  UrdfBuilder(const std::string& xml, std::string source, std::filesystem::path source_file,
              std::filesystem::path base_dir, const LoadOptions& options)
      : xml_(xml),
        source_(std::move(source)),
        source_file_(std::move(source_file)),
        base_dir_(std::move(base_dir)),
        options_(options),
        cache_(options.mesh_cache ? options.mesh_cache : std::make_shared<MeshCache>()) {}

  RobotModel build() {
    index_xml();
    const urdf::ModelInterfaceSharedPtr urdf = parse_with_urdfdom();
    RobotModel model;
    model.name_ = urdf->getName();
    model.source_file_ = source_file_;
    add_links(*urdf, model);
    add_joints(*urdf, model);
    model.root_ = model.link_by_name_.at(urdf->getRoot()->name);
    resolve_mimics(model);
    model.finish();
    return model;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw RobotModelError(SourceLocation{source_, line, 0}, message);
  }
  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw RobotModelError(SourceLocation{source_, line, column}, message);
  }
  int link_line(std::string_view name) const {
    auto it = index_.link_line.find(name);
    return it == index_.link_line.end() ? 0 : it->second;
  }
  int joint_line(std::string_view name) const {
    auto it = index_.joint_line.find(name);
    return it == index_.joint_line.end() ? 0 : it->second;
  }

  void index_xml() {
    TiXmlDocument doc;
    doc.Parse(xml_.c_str());
    if (doc.Error()) {
      // Let urdfdom have its say too: its message is what other tools would print.
      std::vector<std::string> urdfdom_errors;
      {
        ConsoleCapture capture;
        (void)urdf::parseURDF(xml_);
        urdfdom_errors = capture.errors();
      }
      fail(doc.ErrorRow(), doc.ErrorCol(),
           std::string("malformed XML: ") + doc.ErrorDesc() + " (" + urdfdom_says(urdfdom_errors) + ")");
    }
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (robot == nullptr) {
      const TiXmlElement* root = doc.RootElement();
      fail(root ? root->Row() : 0,
           std::string("not a URDF: the top element is <") + (root ? root->Value() : "") + ">, not <robot>");
    }
    for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
      const char* name = e->Attribute("name");
      if (name == nullptr) fail(e->Row(), "a <link> has no name");
      if (!index_.link_line.emplace(name, e->Row()).second) {
        fail(e->Row(), std::string("link '") + name + "' is declared twice (first on line " +
                           std::to_string(index_.link_line[name]) + ")");
      }
      index_.link_order.emplace_back(name);
    }
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      const char* name = e->Attribute("name");
      if (name == nullptr) fail(e->Row(), "a <joint> has no name");
      if (!index_.joint_line.emplace(name, e->Row()).second) {
        fail(e->Row(), std::string("joint '") + name + "' is declared twice (first on line " +
                           std::to_string(index_.joint_line[name]) + ")");
      }
      index_.joint_order.emplace_back(name);
      const char* type_attr = e->Attribute("type");
      const std::string type = type_attr ? type_attr : "";
      if ((type == "revolute" || type == "prismatic") && e->FirstChildElement("limit") == nullptr) {
        fail(e->Row(), "joint '" + std::string(name) + "' is " + type +
                           " but has no <limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>");
      }
      if (type == "floating" || type == "planar") {
        fail(e->Row(), "joint '" + std::string(name) + "' is " + type +
                           "; selfsim supports fixed, revolute, continuous and prismatic joints (place a "
                           "free-standing robot with the base pose instead)");
      }
    }
  }

  urdf::ModelInterfaceSharedPtr parse_with_urdfdom() {
    urdf::ModelInterfaceSharedPtr urdf;
    std::vector<std::string> errors, warnings;
    {
      ConsoleCapture capture;
      try {
        urdf = urdf::parseURDF(xml_);
      } catch (const std::exception& e) {  // urdfdom throws for some malformed attributes
        urdf.reset();
        errors = capture.errors();
        errors.emplace_back(e.what());
      }
      if (errors.empty()) errors = capture.errors();
      warnings = capture.warnings();
    }
    if (!urdf) {
      // Point at the element urdfdom names, if it names one: "Joint [x] ...", "link [y]".
      int line = 0;
      for (const auto& message : errors) {
        for (std::size_t open = message.find('['); open != std::string::npos && line == 0;
             open = message.find('[', open + 1)) {
          const auto close = message.find(']', open);
          if (close == std::string::npos) break;
          const std::string_view name(message.data() + open + 1, close - open - 1);
          line = joint_line(name) != 0 ? joint_line(name) : link_line(name);
        }
      }
      fail(line, "urdfdom cannot read the robot (" + urdfdom_says(errors) + ")");
    }
    for (const auto& w : warnings) selfsim::log().warn("{}: urdfdom: {}", source_, w);
    return urdf;
  }

  std::shared_ptr<const TriangleMesh> load_mesh_for(const std::string& link, const char* role, const std::string& uri,
                                                    const std::filesystem::path& path, const Eigen::Vector3d& scale) {
    const int line = link_line(link);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      fail(line, "link '" + link + "': " + role + " mesh '" + uri + "' not found (looked for " + path.string() + ")");
    }
    try {
      return cache_->get(path, scale);
    } catch (const MeshLoadError& e) {
      fail(line,
           "link '" + link + "': cannot load " + role + " mesh '" + uri + "' (" + path.string() + "): " + e.message());
    }
  }

  Geometry convert_geometry(const std::string& link, const char* role, const std::string& name,
                            const urdf::Pose& origin, const urdf::GeometrySharedPtr& geometry) {
    const int line = link_line(link);
    if (!geometry) fail(line, "link '" + link + "': a " + role + " has no geometry");
    Geometry out;
    out.name = name;
    out.origin = to_eigen(origin);
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        out.shape = Box{to_eigen(box.dim)};
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        out.shape = Cylinder{cylinder.radius, cylinder.length};
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
        out.shape = Sphere{sphere.radius};
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
        MeshShape shape;
        shape.uri = mesh.filename;
        shape.scale = to_eigen(mesh.scale);
        try {
          shape.path = resolve_resource(mesh.filename, base_dir_, options_.package_paths);
        } catch (const Error& e) {
          fail(line, "link '" + link + "': " + role + " mesh: " + e.what());
        }
        shape.mesh = load_mesh_for(link, role, shape.uri, shape.path, shape.scale);
        out.shape = std::move(shape);
        break;
      }
      default:
        fail(line, "link '" + link + "': a " + role + " has a geometry type selfsim does not know");
    }
    return out;
  }

  void add_links(const urdf::ModelInterface& urdf, RobotModel& model) {
    for (const auto& name : index_.link_order) {
      const auto it = urdf.links_.find(name);
      if (it == urdf.links_.end()) fail(link_line(name), "urdfdom dropped link '" + name + "'");
      const urdf::Link& source = *it->second;
      Link link;
      link.name = name;
      link.where = SourceLocation{source_, link_line(name), 0};
      for (const auto& c : source.collision_array) {
        if (!c) continue;
        link.collisions.push_back(convert_geometry(name, "collision", c->name, c->origin, c->geometry));
      }
      for (const auto& v : source.visual_array) {
        if (!v) continue;
        // The guard needs only collision geometry: a visual that cannot be loaded (a mesh
        // missing from a robot package, as often happens) is left out with a warning.
        Geometry g;
        try {
          g = convert_geometry(name, "visual", v->name, v->origin, v->geometry);
        } catch (const RobotModelError& e) {
          selfsim::log().warn("{} (the link keeps its collision geometry; only this visual is left out)", e.what());
          continue;
        }
        if (v->material && (v->material->texture_filename.empty() || v->material->color.r != 0 ||
                            v->material->color.g != 0 || v->material->color.b != 0)) {
          const auto& c = v->material->color;
          g.color = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        }
        link.visuals.push_back(std::move(g));
      }
      model.link_by_name_.emplace(name, model.links_.size());
      model.links_.push_back(std::move(link));
    }
  }

  void add_joints(const urdf::ModelInterface& urdf, RobotModel& model) {
    for (const auto& name : index_.joint_order) {
      const int line = joint_line(name);
      const auto it = urdf.joints_.find(name);
      if (it == urdf.joints_.end()) fail(line, "urdfdom dropped joint '" + name + "'");
      const urdf::Joint& source = *it->second;
      Joint joint;
      joint.name = name;
      joint.where = SourceLocation{source_, line, 0};
      switch (source.type) {
        case urdf::Joint::FIXED:
          joint.type = JointType::Fixed;
          break;
        case urdf::Joint::REVOLUTE:
          joint.type = JointType::Revolute;
          break;
        case urdf::Joint::CONTINUOUS:
          joint.type = JointType::Continuous;
          break;
        case urdf::Joint::PRISMATIC:
          joint.type = JointType::Prismatic;
          break;
        default:
          fail(line, "joint '" + name + "' has a type selfsim does not support");
      }
      const auto parent = model.link_by_name_.find(source.parent_link_name);
      const auto child = model.link_by_name_.find(source.child_link_name);
      if (parent == model.link_by_name_.end() || child == model.link_by_name_.end()) {
        fail(line, "joint '" + name + "' connects unknown links '" + source.parent_link_name + "' and '" +
                       source.child_link_name + "'");
      }
      joint.parent_link = parent->second;
      joint.child_link = child->second;
      joint.origin = to_eigen(source.parent_to_joint_origin_transform);
      if (joint.is_moving()) {
        const Eigen::Vector3d axis = to_eigen(source.axis);
        if (!(axis.norm() > 1e-12)) fail(line, "joint '" + name + "' has a zero axis");
        joint.axis = axis.normalized();
      }
      if (joint.is_moving() && source.limits) {
        const urdf::JointLimits& l = *source.limits;
        if (joint.type != JointType::Continuous) {
          if (!(l.lower <= l.upper)) {
            fail(line, "joint '" + name + "' has lower limit " + std::to_string(l.lower) + " above upper limit " +
                           std::to_string(l.upper));
          }
          joint.limits.lower = l.lower;
          joint.limits.upper = l.upper;
        }
        if (l.velocity < 0) fail(line, "joint '" + name + "' has a negative velocity limit");
        if (l.effort < 0) fail(line, "joint '" + name + "' has a negative effort limit");
        joint.limits.velocity = l.velocity;
        joint.limits.effort = l.effort;
      }
      if (source.mimic) {
        if (!joint.is_moving())
          fail(line, "joint '" + name + "' is fixed but mimics '" + source.mimic->joint_name + "'");
        mimic_leaders_.emplace_back(model.joints_.size(), source.mimic->joint_name);
        joint.mimic = Mimic{0, source.mimic->multiplier, source.mimic->offset};
      }
      model.joint_by_name_.emplace(name, model.joints_.size());
      model.links_[joint.child_link].parent_joint = model.joints_.size();
      model.links_[joint.parent_link].child_joints.push_back(model.joints_.size());
      model.joints_.push_back(std::move(joint));
    }
  }

  void resolve_mimics(RobotModel& model) {
    for (const auto& [follower, leader_name] : mimic_leaders_) {
      Joint& joint = model.joints_[follower];
      const auto leader = model.joint_by_name_.find(leader_name);
      if (leader == model.joint_by_name_.end()) {
        fail(joint.where.line, "joint '" + joint.name + "' mimics '" + leader_name + "', which is not a joint");
      }
      if (!model.joints_[leader->second].is_moving()) {
        fail(joint.where.line, "joint '" + joint.name + "' mimics '" + leader_name + "', which is fixed");
      }
      joint.mimic->joint = leader->second;
    }
    // No cycles: following leaders from any joint must end at a joint that mimics nothing.
    for (const auto& [follower, leader_name] : mimic_leaders_) {
      std::set<std::size_t> seen{follower};
      std::size_t at = follower;
      while (model.joints_[at].mimic) {
        at = model.joints_[at].mimic->joint;
        if (!seen.insert(at).second) {
          fail(model.joints_[follower].where.line,
               "joint '" + model.joints_[follower].name + "' is in a cycle of mimic joints");
        }
      }
    }
  }

  const std::string& xml_;
  std::string source_;
  std::filesystem::path source_file_;
  std::filesystem::path base_dir_;
  const LoadOptions& options_;
  std::shared_ptr<MeshCache> cache_;
  XmlIndex index_;
  std::vector<std::pair<std::size_t, std::string>> mimic_leaders_;
};

RobotModel RobotModel::load(const std::filesystem::path& urdf_file, const LoadOptions& options) {
  const SourceLocation where{urdf_file.string()};
  std::error_code ec;
  if (!std::filesystem::exists(urdf_file, ec)) throw RobotModelError(where, "URDF file does not exist");
  if (std::filesystem::is_directory(urdf_file, ec)) throw RobotModelError(where, "URDF path is a folder, not a file");
  std::ifstream in(urdf_file, std::ios::binary);
  if (!in) throw RobotModelError(where, std::string("cannot open the URDF file: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw RobotModelError(where, "cannot read the URDF file");
  const std::filesystem::path absolute = std::filesystem::absolute(urdf_file).lexically_normal();
  return UrdfBuilder(text.str(), urdf_file.string(), absolute, absolute.parent_path(), options).build();
}

RobotModel RobotModel::parse(const std::string& urdf_xml, const std::string& source,
                             const std::filesystem::path& base_dir, const LoadOptions& options) {
  return UrdfBuilder(urdf_xml, source, {}, base_dir, options).build();
}

}  // namespace selfsim::robot
