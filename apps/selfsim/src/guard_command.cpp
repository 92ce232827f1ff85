// `selfsim guard check URDF --poses FILE.csv [--package-path NAME=DIR ...] [--srdf FILE]
//      [--allowed adjacent|computed] [--allowed-file FILE] [--margin METRES] [--details]`
//   prints one line per pose: ok, self_collision LINK_A LINK_B, limit JOINT, nan JOINT.
// `selfsim guard allowed URDF [--package-path NAME=DIR ...] [--samples N] [--seed S]
//      [--margin METRES] [--out FILE]`
//   computes the allowed-collision set (adjacent, default, always, never) and writes it
//   beside the model (URDF_DIR/STEM.allowed.yaml) or to FILE.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/guard/pose_csv.hpp"
#include "selfsim/guard/srdf.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::cli {
namespace {

robot::RobotModel load_model(const std::string& urdf, const std::vector<std::string>& package_paths) {
  robot::LoadOptions load;
  for (const auto& entry : package_paths) robot::add_package_path(load.package_paths, entry);
  return robot::RobotModel::load(urdf, load);
}

}  // namespace

void add_guard_command(CLI::App& app) {
  auto* guard = app.add_subcommand("guard", "The collision guard: check poses, compute allowed-collision sets");
  guard->require_subcommand(1);

  struct CheckOptions {
    std::string urdf, poses, srdf, allowed = "computed", allowed_file;
    std::vector<std::string> package_paths;
    double margin = guard::GuardOptions{}.margin;
    bool details = false;
  };
  auto check_opts = std::make_shared<CheckOptions>();
  auto* check = guard->add_subcommand("check", "Check each pose of a CSV file: ok, self_collision A B, limit JOINT");
  check->add_option("URDF", check_opts->urdf, "The robot's URDF file")->required();
  check->add_option("--poses", check_opts->poses, "CSV: a header row naming joints, then one pose per row")->required();
  check
      ->add_option("--package-path", check_opts->package_paths,
                   "Where package://NAME/... resolves: NAME=DIR (repeatable)")
      ->type_name("NAME=DIR");
  check->add_option("--srdf", check_opts->srdf, "An SRDF whose disable_collisions pairs join the allowed set");
  check
      ->add_option("--allowed", check_opts->allowed,
                   "adjacent: only adjacent links (and the SRDF's); computed: also the sampled pairs stored beside "
                   "the URDF (STEM.allowed.yaml, computed now if absent or stale)")
      ->check(CLI::IsMember({"adjacent", "computed"}))
      ->capture_default_str();
  check->add_option("--allowed-file", check_opts->allowed_file, "The computed allowed-collision file to use");
  check
      ->add_option("--margin", check_opts->margin,
                   "Safety margin between links in metres; 0 checks true contact (penetration)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  check->add_flag("--details", check_opts->details, "Add values, bounds and distances to each line");
  check->callback([o = check_opts] {
    const robot::RobotModel model = load_model(o->urdf, o->package_paths);
    guard::AllowedCollisions allowed = guard::adjacent_pairs(model);
    if (o->allowed == "computed") {
      const std::filesystem::path file =
          o->allowed_file.empty() ? guard::default_allowed_file(o->urdf) : std::filesystem::path(o->allowed_file);
      bool loaded = false;
      if (std::filesystem::exists(file)) {
        guard::AllowedFile f = guard::load_allowed_collisions(file);
        if (!o->allowed_file.empty() || f.model_hash == guard::model_hash(model)) {
          f.allowed.check_links(model, file.string());
          allowed.merge(f.allowed);
          loaded = true;
        } else {
          std::cerr << "selfsim: " << file.string()
                    << " was computed for another version of the URDF; computing the allowed set again "
                       "(regenerate it with `selfsim guard allowed`)\n";
        }
      } else if (!o->allowed_file.empty()) {
        throw Error("the allowed-collision file " + file.string() + " does not exist");
      }
      if (!loaded) allowed.merge(guard::compute_allowed_collisions(model));
    }
    if (!o->srdf.empty()) {
      guard::AllowedCollisions srdf = guard::load_srdf_disabled_collisions(o->srdf);
      srdf.check_links(model, o->srdf);
      allowed.merge(srdf);
    }
    guard::GuardOptions options;
    options.margin = o->margin;
    guard::CollisionGuard checker(model, std::move(allowed), options);
    const guard::PoseTable table = guard::read_pose_csv(o->poses, model);
    std::ostringstream out;
    out << std::setprecision(6);
    for (const auto& q : table.poses) {
      const guard::Verdict v = checker.check_pose(q);
      out << v.str();
      if (o->details) {
        if (v.kind == guard::VerdictKind::Limit) out << " value " << v.value << " bound " << v.bound;
        if (v.kind == guard::VerdictKind::SelfCollision) out << " distance " << v.distance;
      }
      out << "\n";
    }
    std::cout << out.str();
  });

  struct AllowedOptions {
    std::string urdf, out;
    std::vector<std::string> package_paths;
    guard::ComputeAllowedOptions compute;
  };
  auto allowed_opts = std::make_shared<AllowedOptions>();
  auto* allowed = guard->add_subcommand(
      "allowed", "Compute the allowed-collision set (adjacent, default, always, never) by sampling random poses");
  allowed->add_option("URDF", allowed_opts->urdf, "The robot's URDF file")->required();
  allowed
      ->add_option("--package-path", allowed_opts->package_paths,
                   "Where package://NAME/... resolves: NAME=DIR (repeatable)")
      ->type_name("NAME=DIR");
  allowed->add_option("--samples", allowed_opts->compute.samples, "Random poses to sample")->capture_default_str();
  allowed->add_option("--seed", allowed_opts->compute.seed, "Random seed")->capture_default_str();
  allowed->add_option("--margin", allowed_opts->compute.margin, "A pair closer than this collides (metres)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  allowed->add_option("--out", allowed_opts->out, "Output file (default: URDF_DIR/STEM.allowed.yaml)");
  allowed->callback([o = allowed_opts] {
    const robot::RobotModel model = load_model(o->urdf, o->package_paths);
    const guard::AllowedCollisions set = guard::compute_allowed_collisions(model, o->compute);
    const std::filesystem::path file =
        o->out.empty() ? guard::default_allowed_file(o->urdf) : std::filesystem::path(o->out);
    guard::save_allowed_collisions(set, model, o->compute, file);
    std::map<std::string, int> by_reason;
    for (const auto& [a, b, r] : set.pairs()) ++by_reason[r];
    std::cout << "wrote " << file.string() << ": " << set.size() << " allowed pairs";
    for (const auto& [r, n] : by_reason) std::cout << ", " << n << " " << r;
    std::cout << "\n";
  });
}

}  // namespace selfsim::cli
