// The checks of text meshes before assimp reads them (mesh_text_check.hpp): files assimp read as
// other geometry are refused with the line, good files of every accepted spelling pass, and
// through loadMesh the refusal is the loader's error.
#include "ssch/fit/mesh_text_check.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <string>

#include "ssch/fit/mesh_loader.hpp"
#include "support/scratch_dir.hpp"

namespace ssch::fit {
namespace {

class MeshTextCheck : public ::testing::Test {
 protected:
  /// The error checkMeshText gives for `text` in a file called `name`, or "" if it passes.
  std::string error(const std::string& name, const std::string& text) {
    const std::filesystem::path file = dir_.write(name, text);
    try {
      checkMeshText(file, name);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << e.what();
      return e.what();
    }
    return {};
  }

  /// The fraction cut checkMeshText finds in `text`.
  double cut(const std::string& name, const std::string& text) {
    return checkMeshText(dir_.write(name, text), name).fraction_cut;
  }

  test::ScratchDir dir_{"mesh_text_check_test"};
};

constexpr const char* kFaces = "f 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";

TEST_F(MeshTextCheck, ObjVertexLinesOfEveryAcceptedSpellingPass) {
  EXPECT_EQ(error("a.obj", std::string("# comment\nv 0 0 0\nv 1 0 0 1\nv 0 1 0 0.5 0.5 0.5\n"
                                       "v +.5 -1,5e-3 2E+2 # trailing comment\nvn 0 0\nvt 0\n") +
                               kFaces),
            "");
  EXPECT_EQ(error("b.obj", "v 0 0 nan\nv INF -Infinity 1\no x\n"),
            "");  // refused later: not finite
  EXPECT_EQ(error("c.obj", "v\t0\t0\t0\r\nv 1 0 0\r\n"), "");
}

TEST_F(MeshTextCheck, ObjVertexLinesThatShiftTheIndicesAreRefused) {
  EXPECT_EQ(error("w.obj", std::string("v 0 0 0\nv 1 0 0\nv abc 1 0\n") + kFaces),
            "w.obj: line 3: a vertex coordinate is not a number: 'abc'");
  EXPECT_EQ(error("two.obj", "v 0 0 0\nv 0 1\n"),
            "two.obj: line 2: a vertex needs 3, 4 (x y z w) or 6 (x y z r g b) numbers, this one "
            "has 2");
  EXPECT_NE(error("five.obj", "v 0 0 0 1 1\n").find("this one has 5"), std::string::npos);
  EXPECT_NE(error("none.obj", "v\n").find("this one has 0"), std::string::npos);
  for (const char* bad : {"1e", "0x1p3", "1..2", "1.2.3", "--1", ".", "e5", "1e+", "nanx"}) {
    EXPECT_NE(error("n.obj", std::string("v 0 0 ") + bad + "\n").find("is not a number"),
              std::string::npos)
        << bad;
  }
}

constexpr const char* kPlyHeader =
    "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\n"
    "end_header\n";

TEST_F(MeshTextCheck, AsciiPlyMustHoldWhatItsHeaderDeclares) {
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  EXPECT_EQ(error("good.ply", kPlyHeader + vertices + "3 0 1 2\n\n4 0 1 2 3\n"), "");
  EXPECT_EQ(error("short.ply", kPlyHeader + vertices + "3 0 1 2\n"),
            "short.ply: the file ends after 1 of the 2 'face' lines its header declares "
            "(truncated?)");
  EXPECT_EQ(error("long.ply", kPlyHeader + vertices + "3 0 1 2\n3 0 1 3\n3 0 2 3\n"),
            "long.ply: line 17: more data than the header declares");
  EXPECT_EQ(error("list.ply", kPlyHeader + vertices + "3 0 1 2\n3 0 1\n"),
            "list.ply: line 16: 'face' 2 of 2 needs 4 numbers, the line has 3");
  EXPECT_EQ(error("count.ply", kPlyHeader + vertices + "3 0 1 2\nx 0 1 2\n"),
            "count.ply: line 16: a list length is not a count: 'x'");
  EXPECT_EQ(error("word.ply", kPlyHeader + std::string("0 0 0\n1 zero 0\n")),
            "word.ply: line 12: not a number: 'zero'");
  EXPECT_NE(error("bad-count.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n")
                .find("element 'vertex' has no count: '-3'"),
            std::string::npos);
}

TEST_F(MeshTextCheck, BinaryPlyIsLeftToAssimp) {
  EXPECT_EQ(error("b.ply",
                  "ply\nformat binary_little_endian 1.0\nelement vertex 9\nproperty float x\n"
                  "end_header\n\x01\x02"),
            "");
}

constexpr const char* kFacet =
    "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n "
    "endloop\nendfacet\n";

TEST_F(MeshTextCheck, AsciiStlMustEndWithEndsolidAndHoldThreeNumbersAVertex) {
  EXPECT_EQ(error("good.stl", std::string("solid a\n") + kFacet + "endsolid a\n\n"), "");
  EXPECT_EQ(error("two.stl", std::string("solid a\n") + kFacet + "endsolid a\nsolid b\n" + kFacet +
                                 "endsolid\n"),
            "");
  EXPECT_EQ(error("cut.stl", std::string("solid a\n") + kFacet),
            "cut.stl: the ASCII STL ends without 'endsolid' (truncated?)");
  EXPECT_EQ(error("v.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n"),
            "v.stl: line 4: a vertex needs 3 numbers, this one has 2");
  EXPECT_EQ(error("w.stl", "solid a\nvertex 0 0 one\nendsolid\n"),
            "w.stl: line 2: a vertex coordinate is not a number: 'one'");
}

TEST_F(MeshTextCheck, BinaryStlIsLeftToAssimpEvenWithASolidHeader) {
  std::string binary = "solid but binary";
  binary.resize(80, ' ');
  binary += std::string("\x01\0\0\0", 4);  // one triangle
  binary += std::string(50, '\0');
  ASSERT_EQ(binary.size(), 134u);
  EXPECT_EQ(error("b.stl", binary), "");
}

TEST_F(MeshTextCheck, ColladaUnitsMustBePositiveNumbersOfMetres) {
  auto dae = [](const std::string& unit) {
    return "<?xml version=\"1.0\"?>\n<COLLADA>\n<asset>" + unit +
           "<up_axis>Z_UP</up_axis></asset>\n</COLLADA>\n";
  };
  EXPECT_EQ(error("mm.dae", dae("<unit name=\"millimeter\" meter=\"0.001\"/>")), "");
  EXPECT_EQ(error("quotes.dae", dae("<unit meter='1E-2' name='cm'></unit>")), "");
  EXPECT_EQ(error("default.dae", dae("<unit name=\"meter\"/>")), "");
  EXPECT_EQ(error("units.dae", dae("<units meter=\"-1\"/>")), "");  // not a <unit> tag
  EXPECT_EQ(error("neg.dae", dae("<unit name=\"x\" meter=\"-0.001\"/>")),
            "neg.dae: line 3: <unit meter='-0.001'>: the unit must be a positive number of metres");
  EXPECT_NE(error("zero.dae", dae("<unit meter=\"0\"/>")).find("meter='0'"), std::string::npos);
  EXPECT_NE(error("word.dae", dae("<unit meter=\"abc\"/>")).find("meter='abc'"), std::string::npos);
  EXPECT_NE(error("inf.dae", dae("<unit meter=\"inf\"/>")).find("meter='inf'"), std::string::npos);
  EXPECT_NE(error("huge.dae", dae("<unit meter=\"1e999\"/>")).find("meter='1e999'"),
            std::string::npos);
  // A tag over several lines, and the first of two on a line.
  EXPECT_EQ(error("lines.dae", "<COLLADA><asset><unit\n  name=\"x\"\n  meter = \"-2\"\n/>"),
            "lines.dae: line 4: <unit meter='-2'>: the unit must be a positive number of metres");
  EXPECT_NE(error("two.dae", "<unit meter=\"1\"/><unit meter=\"-1\"/>").find("meter='-1'"),
            std::string::npos);
}

TEST_F(MeshTextCheck, OtherFormatsPass) {
  EXPECT_EQ(error("x.off", "v abc\n"), "");  // an OFF's words that are not numbers are assimp's
  EXPECT_EQ(error("x.dae", "v abc\n"), "");
  EXPECT_EQ(error("x.gltf", "<unit meter=\"-1\"/>"), "");
}

TEST_F(MeshTextCheck, NumbersAssimpMisreadsAreRefusedInEveryTextFormat) {
  // Measured on assimp 5.2: 99999999999999999999 is read as 0, 30000000000000000000e-15 as
  // 11553.26, 1e99999999999999999999 as 1.
  const std::string twenty = "30000000000000000000e-15";
  const std::string misread =
      "assimp misreads a number with more than 19 digits before its "
      "point or in its exponent: ";
  EXPECT_EQ(error("i.obj", "v 0 0 0\nv " + twenty + " 0 1\n"),
            "i.obj: line 2: " + misread + "'" + twenty + "'");
  EXPECT_EQ(error("e.obj", "v 1e99999999999999999999 0 1\n"),
            "e.obj: line 1: " + misread + "'1e99999999999999999999'");
  EXPECT_EQ(error("i.ply", std::string(kPlyHeader) + "0 0 0\n" + twenty + " 0 0\n"),
            "i.ply: line 12: " + misread + "'" + twenty + "'");
  EXPECT_EQ(error("i.stl", "solid a\nvertex 0 " + twenty + " 0\nendsolid\n"),
            "i.stl: line 2: " + misread + "'" + twenty + "'");
  EXPECT_EQ(error("i.off", "OFF\n3 1 0\n0 0 0\n1 0 " + twenty + "\n"),
            "i.off: line 4: " + misread + "'" + twenty + "'");
  EXPECT_EQ(
      error("i.dae", "<COLLADA>\n<float_array count=\"3\">0 0\n " + twenty + "</float_array>\n"),
      "i.dae: line 3: " + misread + "'" + twenty + "'");
  // 19 digits are read right; leading zeros are not significant.
  EXPECT_EQ(
      error("19.obj", "v 9999999999999999999 0000000000000000000000001 1e0000000000000000000009\n"),
      "");
  EXPECT_NE(error("long.obj", "v 0 0 1." + std::string(300, '0') + "\n")
                .find("line 1: a number of more than 256 characters: '1.000"),
            std::string::npos);
  EXPECT_EQ(error("huge.obj", "v 0.1234567890123456789e30 0 0\n"),
            "huge.obj: line 1: '0.1234567890123456789e30' has more than 15 digits after its "
            "point, which assimp drops, and its exponent makes them worth more than 1e9 m");
  // In a Collada file, attributes, comments and words are not the elements' numbers.
  EXPECT_EQ(error("words.dae", "<COLLADA id=\"" + twenty + "\"><!-- " + twenty + " -->\n<p>x" +
                                   twenty + " abc</p>"),
            "");
}

TEST_F(MeshTextCheck, TheFractionCutIsWhatTheDroppedDigitsCanBeWorth) {
  EXPECT_EQ(cut("plain.obj", "v 0.123456789012345 1 2\nvt 0.1234567890123456789 0\n"), 0.0);
  EXPECT_EQ(cut("long.obj", "v 0.1234567890123456789 1 2\n"), 1e-15);
  EXPECT_EQ(cut("exp.obj", "v 0.00000000000000012345e16 1 2\nv 1.1234567890123456789e-5 0 0\n"),
            10.0);
  EXPECT_EQ(cut("neg.obj", "v 1.1234567890123456789e-5 0 0\n"), 1e-20);
  EXPECT_EQ(
      cut("a.ply", std::string(kPlyHeader) +
                       "0 0 0\n1 0 0\n0 1 0\n0 0 1.00000000000000001e2\n3 0 1 2\n4 0 1 2 3\n"),
      1e-13);
  EXPECT_EQ(cut("a.stl", "solid a\nvertex 0 0 0.10000000000000000001E+1\nendsolid\n"), 1e-14);
  EXPECT_EQ(cut("a.off", "OFF # 0.00000000000000000001e30\n3 1 0\n0 0 0.12345678901234567\n"),
            1e-15);
  EXPECT_EQ(cut("a.dae",
                "<COLLADA><unit meter=\"0.0010000000000000000001e3\"/><!--\n"
                "0.1234567890123456789e5 --><matrix>1 0 0 0.1234567890123456789e1 0 1 0 0 0 0 1 0 "
                "0 0 0 1\n"
                "</matrix>"),
            1e-14);
  std::string binary(80, ' ');
  binary += std::string(4, '\0');
  EXPECT_EQ(cut("b.stl", binary), 0.0);
  EXPECT_EQ(cut("x.gltf", "{}"), 1e-15);  // not read: numbers without an exponent
}

TEST_F(MeshTextCheck, ColladaNodeTransformsAssimpMisreadsAreRefused) {
  auto node = [](const std::string& elements) {
    return "<COLLADA><library_visual_scenes><visual_scene>\n<node id=\"n\">\n" + elements +
           "\n<instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>";
  };
  EXPECT_EQ(error("axis.dae", node("<rotate>0 0 2 90</rotate>")),
            "axis.dae: line 3: a <rotate> axis must be a unit vector (assimp does not normalize "
            "it), this one's length is 2.000000");
  EXPECT_EQ(error("few.dae", node("<translate>1 2</translate>")),
            "few.dae: line 3: a <translate> needs 3 numbers, this one has 2");
  EXPECT_NE(
      error("empty.dae", node("<rotate/>")).find("a <rotate> needs 4 numbers, this one has 0"),
      std::string::npos);
  EXPECT_EQ(error("projective.dae", node("<matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1</matrix>")),
            "projective.dae: line 3: a node <matrix>'s last row must be 0 0 0 1 (the fit reads "
            "affine maps)");
  EXPECT_NE(
      error("skew.dae", node("<skew>45 1 0 0 0 1 0</skew>")).find("<skew> transforms are not read"),
      std::string::npos);
  EXPECT_NE(error("lookat.dae", node("<lookat>0 0 1 0 0 0 0 1 0</lookat>")).find("<lookat>"),
            std::string::npos);
  EXPECT_NE(error("far.dae", node("<rotate>0 0 1 1e9</rotate>")).find("turn too far"),
            std::string::npos);
}

TEST_F(MeshTextCheck, ColladaNodeErrorIsTheLargestOverTheNodesOfSeveralElementsOrARotation) {
  auto errorOf = [&](const std::string& name, const std::string& nodes) {
    return checkMeshText(dir_.write(name, "<COLLADA><visual_scene>" + nodes + "</visual_scene>"),
                         name)
        .node_error;
  };
  const std::string geometry = "<instance_geometry url=\"#g\"/>";
  // One matrix, translation or scale a node: covered by the loader's e_m, nothing here.
  EXPECT_EQ(errorOf("one.dae",
                    "<node><matrix>1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1</matrix>"
                    "<node><translate>1 2 3</translate><node><scale>2 2 2</scale>" +
                        geometry + "</node></node></node>"),
            Eigen::Matrix4d::Zero());
  const double u = std::numeric_limits<float>::epsilon() / 2.0;
  const Eigen::Matrix4d turn =
      errorOf("turn.dae", "<node><rotate>0 0 1 180</rotate>" + geometry + "</node>");
  // (32 + 32 pi) u and one product's 12 u in the linear part, nothing in the translation or the
  // last row.
  EXPECT_NEAR(turn(0, 1), (32.0 + 32.0 * std::numbers::pi) * u + 12.0 * u, 1e-12);
  EXPECT_EQ(turn(0, 3), 0.0);
  EXPECT_EQ(turn.row(3), Eigen::RowVector4d::Zero());
  // A rotation then a translation: the lever arm shows in the translation's error; the largest
  // over the nodes is taken entry by entry.
  const Eigen::Matrix4d lever =
      errorOf("lever.dae", "<node><rotate>0 0 1 180</rotate>" + geometry +
                               "</node><node><rotate>0 1 0 90</rotate><translate>100 0 0"
                               "</translate>" +
                               geometry + "</node>");
  EXPECT_GT(lever(0, 3), 100 * 32.0 * u);
  EXPECT_EQ(lever(0, 1), turn(0, 1));
  // A parent's elements count for the geometry of its children; a camera's do not count.
  EXPECT_EQ(
      errorOf("parent.dae", "<node><rotate>0 0 1 180</rotate><node>" + geometry + "</node></node>"),
      turn);
  EXPECT_EQ(errorOf("camera.dae",
                    "<node><translate>7 -6 5</translate><rotate>0 0 1 46</rotate>"
                    "<instance_camera url=\"#c\"/></node>"),
            Eigen::Matrix4d::Zero());
  // assimp composes a node's elements wherever they stand among its children.
  EXPECT_EQ(errorOf("after.dae", "<node><rotate>0 0 1 180</rotate>" + geometry +
                                     "<node/><rotate>0 0 1 90</rotate></node>"),
            errorOf("before.dae", "<node><rotate>0 0 1 180</rotate><rotate>0 0 1 90</rotate>" +
                                      geometry + "</node>"));
  // A NaN is left to the loader, which refuses the non-finite node transform.
  EXPECT_EQ(errorOf("nan.dae", "<node><rotate>0 0 1 nan</rotate><translate>1 2 3</translate>" +
                                   geometry + "</node>"),
            Eigen::Matrix4d::Zero());
  EXPECT_EQ(errorOf("none.obj", "v 0 0 0\n"), Eigen::Matrix4d::Zero());
}

TEST_F(MeshTextCheck, LoadMeshRefusesWhatTheCheckRefuses) {
  const std::filesystem::path file =
      dir_.write("w.obj", std::string("v 0 0 0\nv 1 0 0\nv abc 1 0\nv 0 1 0\nv 0 0 1\n") + kFaces);
  try {
    loadMesh(file);
    FAIL() << "the shifted OBJ was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ": line 3: a vertex coordinate is not a "
                                         "number: 'abc'");
  }
}

}  // namespace
}  // namespace ssch::fit
