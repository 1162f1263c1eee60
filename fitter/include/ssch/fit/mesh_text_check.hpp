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
#pragma once

#include <filesystem>
#include <string>

namespace ssch::fit {

/// Checks `file` as its extension says (.obj, .ply, .stl, .dae; any case); other formats pass.
/// Throws InputError "SOURCE: line N: ..." (or "SOURCE: ..." for a file cut short) for the defects
/// above.
void checkMeshText(const std::filesystem::path& file, const std::string& source);

}  // namespace ssch::fit
