// The bodies of the real robots in ../shared/robots (panda, ur5, icub, baxter), one per link with
// collision geometry, for the fitter's regression test and benchmark. Read with urdfdom: each
// <collision> element's mesh (assimp, ssch::fit::loadMesh, with the element's scale and origin) in
// the link frame; the elements of a link are merged into one body. Links whose collision geometry
// is only URDF primitives (box, cylinder, sphere) are skipped: tessellating them is the URDF
// loader's job (helper `urdf`), and a primitive's hull is not a CAD mesh.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch::fit::test {

struct RobotBody {
  std::string robot;  ///< "panda"
  std::string link;   ///< "panda_link3"
  std::vector<Vec3> vertices;
};

/// The robots the benchmark and the regression test use, in this order.
const std::vector<std::string>& robotNames();

/// The folder holding the robots: $SSCH_ROBOTS_DIR, else SOURCE/../shared/robots with SOURCE from
/// $SSCH_SOURCE_DIR (set by ctest), else `fallback_source`/../shared/robots.
std::filesystem::path robotsDir(const std::filesystem::path& fallback_source);

/// The mesh bodies of `dir`/robot.urdf, in the URDF's link order (urdfdom keeps links by name,
/// so this is by name). Throws std::runtime_error when the URDF cannot be read.
std::vector<RobotBody> loadRobotBodies(const std::filesystem::path& dir, const std::string& robot);

}  // namespace ssch::fit::test
