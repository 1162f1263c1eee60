// Checks of text mesh files that assimp reads leniently, made before assimp reads them. Measured
// on assimp 5.2, these files were fitted with exit code 0, as geometry other than the file's:
//  - OBJ: a `v` line with a word where a number belongs (`v abc 1 0`) is dropped, so every later
//    face index names the next vertex; a `v` line with two numbers made the faces' indices out of
//    range, reported as such.
//  - ASCII PLY: a header that declares 5 vertices over 4 vertex lines reads the first face line
//    as the fifth vertex, and the faces from there on shifted.
//  - ASCII STL: a file cut short (no `endsolid`) is read up to the cut.
//  - Collada: `<unit meter="-0.001">` scales the scene by -0.001, a point reflection (the fit of
//    a mirrored body); `meter="abc"` is read as 1.
// So an OBJ's `v` lines must hold 3, 4 (x y z w) or 6 (x y z r g b) numbers; an ASCII PLY's
// data must be exactly the lines its header declares, each with the numbers its properties need;
// an ASCII STL's `vertex` lines must hold 3 numbers and its last line must be `endsolid`; every
// Collada `<unit>`'s `meter` must be a positive finite number (none is 1). A number
// is what assimp's fast_atoreal_move reads in full: [+-] digits [. or , digits] [e [+-] digits],
// or nan / inf / infinity (any case), which the loader then refuses as not finite. Binary files
// (PLY's binary formats, an STL whose size is 84 + 50 x its triangle count) are not checked here.
//
// The numbers themselves: fast_atoreal_move reads only 15 digits after the point, and an integer
// part or exponent of more than 19 digits as 0 or as a wrapped value (measured on assimp 5.2, in
// OBJ, OFF, ASCII PLY, ASCII STL and a Collada <float_array>: 0.00000000000000012345e16 is read as
// 0, 99999999999999999999 as 0, 30000000000000000000e-15 as 11553.26). So every number of the
// geometry (OBJ `v` lines, PLY data, STL `vertex` lines, every word of an OFF file, the text of
// Collada elements) is also read here: one of more than 19 significant digits before its point
// or in its exponent, or of more than 256 characters (the OBJ reader copies a word into a fixed
// buffer, and read 1.000...0e2 of 5,000 characters as 1), is refused; for the others, the largest
// error of the dropped digits is returned, so that the loader's rounding bound covers it
// (MeshPart::rounding).
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <string>

namespace ssch::fit {

/// What the check learnt of how assimp will read the file's numbers.
struct MeshTextNumbers {
  /// The largest error, in the file's unit, of the digits assimp drops after the 15th decimal:
  /// below 10^(e - 15) for a number with more than 15 digits there and exponent e (0 without
  /// one). 0 if no number has more than 15; 1e-15 for a format not read here (glTF, 3MF, the
  /// others), which covers numbers written without an exponent.
  double fraction_cut = 0.0;
  /// Collada: how far assimp's composition of a node's transform elements (several, or a
  /// <rotate>) can move the node matrix's entries, the entrywise largest over the file's nodes
  /// (derived in mesh_text_check.cpp); zero for other formats.
  Eigen::Matrix4d node_error = Eigen::Matrix4d::Zero();
};

/// Checks `file` as its extension says (.obj, .ply, .stl, .off, .dae; any case); other formats
/// pass. Throws InputError "SOURCE: line N: ..." (or "SOURCE: ..." for a file cut short) for the
/// defects above.
MeshTextNumbers checkMeshText(const std::filesystem::path& file, const std::string& source);

}  // namespace ssch::fit
