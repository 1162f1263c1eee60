// The bodies of the real robots in ../shared/robots (panda, ur5, icub, baxter) for the fitter's
// regression test and benchmark, exactly as `ssch-fit ROBOT.urdf` sees them: the product's URDF
// loader (loadUrdf, urdf_loader.hpp) and robotInput (urdf_model.hpp) with default options, i.e.
// one body per link with collision geometry (meshes with scale and origin, URDF primitives
// tessellated), in its model frame (a link below fixed joints is expressed in the frame it is
// merged into), in the URDF's link order.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch::fit::test {

struct RobotBody {
  std::string robot;   ///< "panda"
  std::string link;    ///< the body's name in the model: "panda_link3"
  std::string source;  ///< what it is made of: "meshes/collision/link3.obj", "box 0.1 x ..."
  std::vector<Vec3> vertices;
};

/// The robots the benchmark and the regression test use, in this order.
const std::vector<std::string>& robotNames();

/// The folder holding the robots: $SSCH_ROBOTS_DIR, else SOURCE/../shared/robots with SOURCE from
/// $SSCH_SOURCE_DIR (set by ctest), else `fallback_source`/../shared/robots.
std::filesystem::path robotsDir(const std::filesystem::path& fallback_source);

/// The bodies of `dir`/robot.urdf. Throws ssch::InputError (one line) when it cannot be read.
std::vector<RobotBody> loadRobotBodies(const std::filesystem::path& dir, const std::string& robot);

}  // namespace ssch::fit::test
