// Meshes: STL (ASCII and binary), OBJ and COLLADA through assimp, with the URDF's scale
// and origin; COLLADA up axis and units; package://, file:// and relative resolution;
// the mesh cache.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/robot/mesh_loader.hpp"
#include "selfsim/robot/resource.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kData = std::filesystem::path(SELFSIM_SOURCE_DIR) / "tests/systems/robot/data";

void expect_bounds(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  EXPECT_TRUE(box.min().isApprox(min, 1e-6) || (box.min() - min).norm() < 1e-6)
      << "min " << box.min().transpose() << ", expected " << min.transpose();
  EXPECT_TRUE(box.max().isApprox(max, 1e-6) || (box.max() - max).norm() < 1e-6)
      << "max " << box.max().transpose() << ", expected " << max.transpose();
}

LoadOptions with_testpkg() {
  LoadOptions options;
  options.package_paths["testpkg"] = kData / "testpkg";
  return options;
}

TEST(MeshLoader, StlObjAndBinaryStlJoinIdenticalVertices) {
  for (const char* file : {"meshes/box.stl", "meshes/box.obj", "testpkg/meshes/box.stl"}) {
    SCOPED_TRACE(file);
    const TriangleMesh mesh = load_mesh(kData / file);
    EXPECT_EQ(mesh.vertices.size(), 8u);
    EXPECT_EQ(mesh.triangles.size(), 12u);
    expect_bounds(mesh.bounds(), {-0.05, -0.1, -0.15}, {0.05, 0.1, 0.15});
    for (const auto& t : mesh.triangles) {
      for (auto i : t) EXPECT_LT(i, mesh.vertices.size());
    }
  }
}

TEST(MeshLoader, ScaleIsPerAxis) {
  const TriangleMesh mesh = load_mesh(kData / "meshes/box.obj", Eigen::Vector3d(2, 3, 4));
  expect_bounds(mesh.bounds(), {-0.1, -0.3, -0.6}, {0.1, 0.3, 0.6});
}

TEST(MeshLoader, ColladaUpAxisComesOutZUp) {
  // Both files hold a 0.1 x 0.1 x 0.4 box standing on the origin along their up axis.
  expect_bounds(load_mesh(kData / "meshes/tall_zup.dae").bounds(), {-0.05, -0.05, 0}, {0.05, 0.05, 0.4});
  expect_bounds(load_mesh(kData / "meshes/tall_yup.dae").bounds(), {-0.05, -0.05, 0}, {0.05, 0.05, 0.4});
}

TEST(MeshLoader, ColladaUnitIsHonoured) {
  // Written in centimetres with <unit meter="0.01"/>.
  expect_bounds(load_mesh(kData / "meshes/tall_zup_cm.dae").bounds(), {-0.05, -0.05, 0}, {0.05, 0.05, 0.4});
}

TEST(MeshLoader, ErrorsNameTheFile) {
  try {
    (void)load_mesh(kData / "meshes/broken.stl");
    FAIL();
  } catch (const MeshLoadError& e) {
    EXPECT_EQ(e.where().file, (kData / "meshes/broken.stl").string());
    EXPECT_THAT(e.what(), HasSubstr("assimp"));
  }
  EXPECT_THROW((void)load_mesh(kData / "meshes/none.stl"), MeshLoadError);
  EXPECT_THROW((void)load_mesh(kData / "meshes"), MeshLoadError);
}

TEST(MeshCache, LoadsEachFileAndScaleOnce) {
  MeshCache cache;
  const auto a = cache.get(kData / "meshes/box.stl");
  const auto b = cache.get(kData / "meshes/../meshes/box.stl");
  EXPECT_EQ(a.get(), b.get());
  const auto c = cache.get(kData / "meshes/box.stl", Eigen::Vector3d(2, 2, 2));
  EXPECT_NE(a.get(), c.get());
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.file_loads(), 2u);
  EXPECT_THROW((void)cache.get(kData / "meshes/broken.stl"), MeshLoadError);
  EXPECT_EQ(cache.size(), 2u);
}

TEST(Resource, ResolvesPackageFileAndRelativeUris) {
  PackagePaths packages;
  add_package_path(packages, "testpkg=" + (kData / "testpkg").string());
  const std::filesystem::path base = "/robots/leo";
  EXPECT_EQ(resolve_resource("package://testpkg/meshes/box.stl", base, packages), kData / "testpkg/meshes/box.stl");
  EXPECT_EQ(resolve_resource("meshes/a.stl", base, packages), "/robots/leo/meshes/a.stl");
  EXPECT_EQ(resolve_resource("../shared/a.stl", base, packages), "/robots/shared/a.stl");
  EXPECT_EQ(resolve_resource("file://meshes/a.stl", base, packages), "/robots/leo/meshes/a.stl");
  EXPECT_EQ(resolve_resource("file:///abs/a.stl", base, packages), "/abs/a.stl");
  EXPECT_EQ(resolve_resource("/abs/a.stl", base, packages), "/abs/a.stl");
  EXPECT_EQ(resolve_resource("meshes/my%20part.stl", base, packages), "/robots/leo/meshes/my part.stl");
  EXPECT_THROW((void)resolve_resource("package://other/a.stl", base, packages), Error);
  EXPECT_THROW((void)resolve_resource("http://example.com/a.stl", base, packages), Error);
  EXPECT_THROW((void)resolve_resource("", base, packages), Error);
}

TEST(Resource, PackagePathOption) {
  PackagePaths packages;
  add_package_path(packages, "a=/x/a");
  add_package_path(packages, "a=/x/a");  // the same again is fine
  EXPECT_EQ(packages.at("a"), "/x/a");
  EXPECT_THROW(add_package_path(packages, "a=/y/a"), Error);
  EXPECT_THROW(add_package_path(packages, "no_equals"), Error);
  EXPECT_THROW(add_package_path(packages, "=/dir"), Error);
  EXPECT_THROW(add_package_path(packages, "name="), Error);
}

TEST(RobotGeometry, MeshesThroughTheUrdfWithScaleAndOrigin) {
  const RobotModel model = RobotModel::load(kData / "meshes.urdf", with_testpkg());

  const Link& base = model.link("base");
  ASSERT_EQ(base.collisions.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<Box>(base.collisions[0].shape));
  EXPECT_TRUE(std::get<Box>(base.collisions[0].shape).size.isApprox(Eigen::Vector3d(0.4, 0.3, 0.2)));
  ASSERT_TRUE(std::holds_alternative<Cylinder>(base.collisions[1].shape));
  EXPECT_DOUBLE_EQ(std::get<Cylinder>(base.collisions[1].shape).radius, 0.05);
  EXPECT_DOUBLE_EQ(std::get<Cylinder>(base.collisions[1].shape).length, 0.3);
  EXPECT_TRUE(base.collisions[1].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_EQ(base.collisions[1].kind(), "cylinder");
  EXPECT_EQ(base.collisions[1].mesh(), nullptr);
  EXPECT_THROW((void)base.collisions[1].mesh_in_link_frame(), Error);
  ASSERT_EQ(base.visuals.size(), 1u);
  EXPECT_DOUBLE_EQ(std::get<Sphere>(base.visuals[0].shape).radius, 0.1);
  ASSERT_TRUE(base.visuals[0].color.has_value());
  EXPECT_TRUE(base.visuals[0].color->isApprox(Eigen::Vector4d(1, 0, 0, 1)));

  // package:// with scale 2 3 4 and origin xyz 1 2 3, yaw a quarter turn.
  const Geometry& scaled = model.link("package_link").collisions.at(0);
  EXPECT_EQ(scaled.name, "scaled");
  ASSERT_NE(scaled.mesh(), nullptr);
  EXPECT_EQ(scaled.mesh()->uri, "package://testpkg/meshes/box.stl");
  EXPECT_EQ(scaled.mesh()->path, kData / "testpkg/meshes/box.stl");
  EXPECT_TRUE(scaled.mesh()->scale.isApprox(Eigen::Vector3d(2, 3, 4)));
  expect_bounds(scaled.mesh()->mesh->bounds(), {-0.1, -0.3, -0.6}, {0.1, 0.3, 0.6});
  const TriangleMesh in_link = scaled.mesh_in_link_frame();
  EXPECT_EQ(in_link.vertices.size(), 8u);
  expect_bounds(in_link.bounds(), {0.7, 1.9, 2.4}, {1.3, 2.1, 3.6});
  // The unscaled visual of the same file is its own mesh.
  const Geometry& unscaled = model.link("package_link").visuals.at(0);
  expect_bounds(unscaled.mesh()->mesh->bounds(), {-0.05, -0.1, -0.15}, {0.05, 0.1, 0.15});

  // Relative paths and file:// resolve against the URDF's folder.
  EXPECT_EQ(model.link("relative_link").collisions.at(0).mesh()->path, kData / "meshes/box.obj");
  EXPECT_EQ(model.link("relative_link").visuals.at(0).mesh()->path, kData / "meshes/box.stl");
  const Link& dae = model.link("file_uri_link");
  EXPECT_EQ(dae.collisions.at(0).mesh()->path, kData / "meshes/tall_zup.dae");
  expect_bounds(dae.collisions.at(0).mesh()->mesh->bounds(), {-0.05, -0.05, 0}, {0.05, 0.05, 0.4});
  expect_bounds(dae.visuals.at(0).mesh()->mesh->bounds(), {-0.05, -0.05, 0}, {0.05, 0.05, 0.4});

  // Every distinct mesh once.
  EXPECT_EQ(model.meshes().size(), 6u);
}

TEST(RobotGeometry, ASharedCacheLoadsFilesOnce) {
  LoadOptions options = with_testpkg();
  options.mesh_cache = std::make_shared<MeshCache>();
  const RobotModel first = RobotModel::load(kData / "meshes.urdf", options);
  const std::size_t loads = options.mesh_cache->file_loads();
  EXPECT_EQ(loads, 6u);
  const RobotModel second = RobotModel::load(kData / "meshes.urdf", options);
  EXPECT_EQ(options.mesh_cache->file_loads(), loads);
  EXPECT_EQ(first.link("relative_link").collisions[0].mesh()->mesh.get(),
            second.link("relative_link").collisions[0].mesh()->mesh.get());
}

}  // namespace
}  // namespace selfsim::robot
