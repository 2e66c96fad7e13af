// The command line: every bad input exits with status 2 and a message naming the file, the
// section and the problem (docs/cli.md); valid edge cases succeed. Library errors name the option
// as in Options; the command line shows the flag instead.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include "scratch_dir.h"
#include "xsr/io/mesh_io.h"

namespace fs = std::filesystem;

namespace {

struct Run { int status; std::string err; };

fs::path scratch() {
  static const xsr::test::ScratchDir dir("xsr_cli");
  return dir.path();
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p.string();
}

// The smallest and largest x of a mesh file's vertices.
std::pair<double, double> x_range(const std::string& path) {
  const xsr::TriangleMesh m = xsr::read_mesh(path);
  REQUIRE(m.V.rows() > 0);
  return {m.V.col(0).minCoeff(), m.V.col(0).maxCoeff()};
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The JSON that `xsr eval REFERENCE RECONSTRUCTION --sections SECTIONS` prints (it must exit 0).
std::string eval_json(const std::string& reference, const std::string& reconstruction, const std::string& sections) {
  const std::string file = (scratch() / "eval.out").string();
  const std::string cmd = std::string(XSR_BINARY) + " eval " + reference + " " + reconstruction + " --sections " +
                          sections + " > " + file + " 2> /dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return read_text(file);
}

// The section_error in eval's JSON.
double section_error_in(const std::string& json) {
  const std::size_t at = json.find("\"section_error\": ");
  REQUIRE(at != std::string::npos);
  return std::stod(json.substr(at + 17));
}

// env: variable assignments put before the command ("XSR_BACKEND=opencl").
Run run_cli(const std::string& args, const std::string& env = "") {
  const std::string err = (scratch() / "stderr.txt").string();
  const std::string cmd = env + " " + std::string(XSR_BINARY) + " " + args + " > /dev/null 2> " + err;
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, s.str()};
}

// Exit status 2 and a message holding each of the given pieces.
void bad(const std::string& args, std::initializer_list<std::string> pieces, const std::string& env = "") {
  const Run r = run_cli(args, env);
  INFO(env, " xsr ", args, "\nstderr: ", r.err);
  CHECK(r.status == 2);
  for (const auto& p : pieces) CHECK(r.err.find(p) != std::string::npos);
}

// Two lines across the unit disc, each with its interval.
const char* good_2d = R"({"dimension": 2, "sections": [
  {"origin": [0, 0], "normal": [0, 1], "contours": [[[-1, 0], [1, 0]]]},
  {"origin": [0, 0], "normal": [1, 0], "contours": [[[0, -1], [0, 1]]]}]})";

std::string sections_2d(const std::string& second) {
  return std::string(R"({"dimension": 2, "sections": [
  {"origin": [0, 0], "normal": [0, 1], "contours": [[[-1, 0], [1, 0]]]}, )") + second + "]}";
}

std::string square(double z, double s, double off = 0.0) {
  std::ostringstream o;
  o << "[[" << -s << "," << -s << "," << z << "],[" << s << "," << -s << "," << z << "],[" << s << "," << s << ","
    << z + off << "],[" << -s << "," << s << "," << z << "]]";
  return o.str();
}
std::string sections_3d(const std::string& second) {
  return R"({"dimension": 3, "sections": [{"origin": [0,0,0], "normal": [0,0,1], "contours": [)" + square(0, 1) +
         "]}, " + second + "]}";
}

}  // namespace

TEST_CASE("2D: valid input reconstructs; beside a line that misses the shape, the curve still holds every interval") {
  const std::string in = write("good2.json", good_2d);
  const std::string out = (scratch() / "good2.wkt").string();
  CHECK(run_cli("reconstruct " + in + " -o " + out + " --resolution 32 --quiet").status == 0);
  CHECK(fs::file_size(out) > 20);
  const std::string miss = write("miss2.json", sections_2d(R"({"origin": [0, 3], "normal": [0, 1], "contours": []})"));
  fs::remove(out);
  CHECK(run_cli("reconstruct " + miss + " -o " + out + " --resolution 32 --quiet").status == 0);
  REQUIRE(fs::exists(out));
  // section_error: every line's intervals are the curve's (none on the empty line).
  CHECK(section_error_in(eval_json(out, out, miss)) < 1e-9);
}

TEST_CASE("eval --sections reports the section error and the components no line cuts") {
  const std::string in = write("eval2.json", good_2d);
  const std::string out = (scratch() / "eval2.wkt").string();
  REQUIRE(run_cli("reconstruct " + in + " -o " + out + " --resolution 32 --quiet").status == 0);
  const std::string ref = write("diamond.wkt", "POLYGON((1 0, 0 1, -1 0, 0 -1, 1 0))");
  const std::string alone = eval_json(ref, out, in);
  CHECK(alone.find("\"section_error\": ") != std::string::npos);
  CHECK(alone.find("\"unsupported_components\": 0") != std::string::npos);
  // a shape with a square beside it that neither line cuts
  const std::string two = write("two.wkt", "MULTIPOLYGON(((3 3, 4 3, 4 4, 3 4, 3 3)),((1 0, 0 1, -1 0, 0 -1, 1 0)))");
  CHECK(eval_json(ref, two, in).find("\"unsupported_components\": 1") != std::string::npos);
}

TEST_CASE("eval --sections: a 3D reconstruction holds its contours (section error at rounding)") {
  const std::string sphere = std::string(XSR_DATA_DIR) + "/meshes/sphere.off";
  const std::string in = (scratch() / "sphere4.json").string(), out = (scratch() / "sphere4.off").string();
  REQUIRE(run_cli("slice " + sphere + " --random 4 --seed 3 -o " + in).status == 0);
  REQUIRE(run_cli("reconstruct " + in + " -o " + out + " --resolution 10 --quiet").status == 0);
  const std::string json = eval_json(sphere, out, in);
  const double conforming = section_error_in(json);
  CHECK(conforming >= 0.0);
  CHECK(conforming < 1e-12);
  CHECK(json.find("\"unsupported_components\": 0") != std::string::npos);
  REQUIRE(run_cli("reconstruct " + in + " -o " + out + " --resolution 10 --quiet --extraction grid").status == 0);
  CHECK(section_error_in(eval_json(sphere, out, in)) > 1e-3);
}

TEST_CASE("slice --parallel --normals: sections with the mesh's normals, which --gradient surface takes") {
  const std::string sphere = std::string(XSR_DATA_DIR) + "/meshes/sphere.off";
  const std::string in = (scratch() / "sphere_normals.json").string(), out = (scratch() / "sphere_normals.off").string();
  REQUIRE(run_cli("slice " + sphere + " --parallel 5 --normals -o " + in).status == 0);
  const std::string text = read_text(in);
  std::size_t sections = 0, normals = 0;
  for (std::size_t at = 0; (at = text.find("\"origin\"", at)) != std::string::npos; ++at) ++sections;
  for (std::size_t at = 0; (at = text.find("\"normals\": [[", at)) != std::string::npos; ++at) ++normals;
  CHECK(sections == 5);
  CHECK(normals == 5);   // each plane cuts the sphere in one contour, each with its normals
  Run r = run_cli("reconstruct " + in + " -o " + out + " --resolution 24 --quiet");
  CHECK(r.status == 0);
  CHECK(r.err.find("only gradient 'surface' uses") != std::string::npos);
  r = run_cli("reconstruct " + in + " -o " + out + " --resolution 24 --quiet --gradient surface");
  CHECK(r.status == 0);
  CHECK(r.err.find("surface normals") == std::string::npos);
  bad("slice " + sphere + " --parallel 5 --normals -o " + (scratch() / "n.csl").string(), {"n.csl", "no surface normals"});
  // 2D: the edges' normals at the interval ends.
  const std::string lines = (scratch() / "square_normals.json").string();
  REQUIRE(run_cli("slice " + write("sqn.wkt", "POLYGON((0 0, 1 0, 1 1, 0 1, 0 0))") + " --parallel 2 --normals -o " + lines)
              .status == 0);
  CHECK(read_text(lines).find("\"normals\": [[") != std::string::npos);
  CHECK(run_cli("reconstruct " + lines + " -o " + (scratch() / "square_normals.wkt").string() + " --gradient surface --quiet")
            .status == 0);
}

TEST_CASE("contours narrower than the grid spacing and an empty result are reported with a warning") {
  const std::string out = (scratch() / "small.wkt").string();
  // a short interval beside the unit cross: kept, with a warning naming it
  const std::string small =
      write("small.json", sections_2d(R"({"origin": [0, 0.5], "normal": [0, 1], "contours": [[[0, 0.5], [0.01, 0.5]]]})"));
  // (2D extraction holds every interval end, so the warning belongs to --extraction grid)
  Run r = run_cli("reconstruct " + small + " -o " + out + " --resolution 32 --quiet --extraction grid");
  CHECK(r.status == 0);
  CHECK(r.err.find("1 contour(s) (the first: section 1, contour 0) are narrower than the grid spacing") != std::string::npos);
  CHECK(r.err.find("empty") == std::string::npos);
  r = run_cli("reconstruct " + small + " -o " + out + " --resolution 32 --quiet");
  CHECK(r.status == 0);
  CHECK(r.err.find("narrower") == std::string::npos);
  // a domain 1000 times the shape at 16 samples: nothing is left, and the user is told
  const std::string huge = write("hugedomain.json", std::string(good_2d).insert(std::string(good_2d).size() - 1,
                                                                                R"(, "domain": {"min": [-1000, -1000], "max": [1000, 1000]})"));
  r = run_cli("reconstruct " + huge + " -o " + out + " --resolution 16 --quiet --extraction grid");
  CHECK(r.status == 0);
  CHECK(r.err.find("the reconstruction is empty") != std::string::npos);
  CHECK(r.err.find("raise the resolution") != std::string::npos);
}

TEST_CASE("contours far finer than the grid: a warning names the flag that thins them, and the flag does") {
  // A sphere by 5 planes, 4000 points per contour: 20 000 points, far under a spacing apart.
  std::ostringstream j;
  j << R"({"dimension": 3, "sections": [)";
  for (int k = 0; k < 5; ++k) {
    const double z = -0.6 + 0.3 * k, r = std::sqrt(1 - z * z);
    j << (k ? "," : "") << R"({"origin": [0, 0, )" << z << R"(], "normal": [0, 0, 1], "contours": [[)";
    for (int i = 0; i < 4000; ++i)
      j << (i ? "," : "") << "[" << r * std::cos(2 * M_PI * i / 4000) << "," << r * std::sin(2 * M_PI * i / 4000) << "," << z << "]";
    j << "]]}";
  }
  j << "]}";
  const std::string dense = write("dense.json", j.str()), out = (scratch() / "dense.off").string();
  Run r = run_cli("reconstruct " + dense + " -o " + out + " --resolution 16 --quiet");
  CHECK(r.status == 0);
  CHECK(r.err.find("the contours have 20000 points") != std::string::npos);
  CHECK(r.err.find("--contour-tolerance 0.00") != std::string::npos);   // the flag, not the field's name
  CHECK(r.err.find("contour_tolerance") == std::string::npos);
  r = run_cli("reconstruct " + dense + " -o " + out + " --resolution 16 --quiet --contour-tolerance 1e-4");
  CHECK(r.status == 0);
  CHECK(r.err.find("the contours have") == std::string::npos);
}

TEST_CASE("a section given twice with the same contours is merged with a warning") {
  const std::string in = write("twice.json", sections_2d(R"({"origin": [5, 0], "normal": [0, -2], "contours": [[[1, 0], [-1, 0]]]})"));
  const Run r = run_cli("reconstruct " + in + " -o " + (scratch() / "twice.wkt").string() + " --resolution 32 --quiet");
  CHECK(r.status == 0);
  CHECK(r.err.find("sections 0 and 1") != std::string::npos);
  CHECK(r.err.find("merged") != std::string::npos);
}

TEST_CASE("2D bad input: exit 2 with file, section and problem") {
  const std::string out = (scratch() / "o.wkt").string();
  auto rec = [&](const std::string& file) { return "reconstruct " + file + " -o " + out + " --quiet"; };
  bad(rec((scratch() / "missing.json").string()), {"missing.json", "cannot read"});
  bad(rec(write("malformed.json", "{\"dimension\": 2, \"sections\": [")), {"malformed.json", "malformed JSON"});
  bad(rec(write("dim.json", R"({"dimension": 4, "sections": []})")), {"dim.json", "dimension"});
  bad(rec(write("zero.json", sections_2d(R"({"origin": [0, 0], "normal": [0, 0], "contours": []})"))),
      {"zero.json", "section 1", "normal is zero"});
  bad(rec(write("inf.json", sections_2d(R"({"origin": [0, 1e999], "normal": [0, 1], "contours": []})"))),
      {"inf.json", "section 1", "finite"});
  bad(rec(write("off.json", sections_2d(R"({"origin": [0, 0.5], "normal": [0, 1], "contours": [[[0, 0.5], [1, 0.7]]]})"))),
      {"off.json", "section 1", "off the line"});
  bad(rec(write("overlap.json", sections_2d(R"({"origin": [0, 0.5], "normal": [0, 1], "contours": [[[-0.5, 0.5], [0.3, 0.5]], [[0.1, 0.5], [0.6, 0.5]]]})"))),
      {"overlap.json", "section 1", "overlap"});
  bad(rec(write("dup.json", sections_2d(R"({"origin": [5, 0], "normal": [0, -2], "contours": [[[-1, 0], [0.5, 0]]]})"))),
      {"dup.json", "sections 0 and 1", "contours differ"});
  bad(rec(write("none.json", R"({"dimension": 2, "sections": []})")), {"none.json", "no sections"});
  const std::string good = write("g.json", good_2d);
  bad("reconstruct " + good + " -o " + out + " --resolution abc", {"resolution"});
  bad("reconstruct " + good + " -o " + out + " --resolution 0", {"resolution"});
  bad("reconstruct " + good + " -o " + out + " --resolution -5", {"resolution"});
  bad("reconstruct " + good + " -o " + out + " --resolution 2000000000", {"resolution", "MiB"});
  bad("reconstruct " + good + " -o " + (scratch() / "o.off").string(), {"o.off", ".wkt or .svg"});
  bad("reconstruct " + good + " -o " + out + " --field nope", {"field", "nope"});
  // shapes (.wkt) for slice, eval and --reference
  const std::string badwkt = write("bad.wkt", "POLYGON((0 0, 1 0, 1 1");
  bad("slice " + badwkt + " --random 3 -o " + (scratch() / "s.json").string(), {"bad.wkt", "malformed WKT"});
  bad("eval " + badwkt + " " + badwkt, {"bad.wkt", "malformed WKT"});
  bad("reconstruct " + good + " -o " + (scratch() / "f.svg").string() + " --reference " + badwkt, {"bad.wkt"});
  bad("slice " + write("sq.wkt", "POLYGON((0 0, 1 0, 1 1, 0 1, 0 0))") + " -o " + (scratch() / "s.json").string(),
      {"--random", "--planes"});
  bad("reconstruct " + good + " -o " + out + " --backend nope", {"backend", "nope"});
  // numeric options out of range or not numbers: refused by name, never replaced by a default
  for (const char* v : {"nan", "-1", "1e-12"}) bad("reconstruct " + good + " -o " + out + " --spacing " + v, {"--spacing"});
  for (const char* v : {"nan", "0", "-5"}) bad("reconstruct " + good + " -o " + out + " --max-memory " + v, {"--max-memory"});
  for (const char* v : {"-3", "100000000"}) bad("reconstruct " + good + " -o " + out + " --threads " + v, {"--threads"});
  for (const char* v : {"inf", "0.5", "nan"})
    bad("reconstruct " + good + " -o " + out + " --domain-scale " + v, {"--domain-scale"});
  for (const char* v : {"-1e-4", "0.5", "nan"})
    bad("reconstruct " + good + " -o " + out + " --contour-tolerance " + v, {"--contour-tolerance"});
  bad("reconstruct " + good + " -o " + out + " --contour-tolerance 1e-4", {"--contour-tolerance", "3D"});   // 2D: nothing to thin
  // too many cells (two lines make four) and absurd plane counts: refused before the work
  bad("reconstruct " + good + " -o " + out + " --max-cells 3", {"--max-cells", "4 cells"});
  for (const char* v : {"0", "nan"}) bad("reconstruct " + good + " -o " + out + " --max-cells " + v, {"--max-cells"});
  bad("slice " + write("sq2.wkt", "POLYGON((0 0, 1 0, 1 1, 0 1, 0 0))") + " --random 20000 -o " +
          (scratch() / "s.json").string(),
      {"--random", "at most 10000"});
  std::string many = R"({"planes": [)";
  for (int i = 0; i < 10001; ++i) many += std::string(i ? ", " : "") + R"({"origin": [0, 0.5], "normal": [0, 1]})";
  bad("slice " + write("sq3.wkt", "POLYGON((0 0, 1 0, 1 1, 0 1, 0 0))") + " --planes " + write("many.json", many + "]}") +
          " -o " + (scratch() / "s.json").string(),
      {"many.json", "10001 planes", "at most 10000"});
}

TEST_CASE("3D contours that cross themselves or each other are repaired with a warning naming them") {
  const std::string out = (scratch() / "repaired.off").string();
  auto rec = [&](const std::string& file) { return "reconstruct " + file + " -o " + out + " --quiet --resolution 16"; };
  Run r = run_cli(rec(write("bowtie.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": [[[0,0,0.5],[1,1,0.5],[1,0,0.5],[0,1,0.5]]]})"))));
  CHECK(r.status == 0);
  CHECK(r.err.find("bowtie.json: section 1, contour 0 crosses or touches itself") != std::string::npos);
  CHECK(r.err.find("the area changed by") != std::string::npos);
  fs::remove(out);
  r = run_cli(rec(write("cross.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": [)" + square(0.5, 0.5) +
                                                ", [[0,0,0.5],[1,0,0.5],[1,0.2,0.5],[0,0.2,0.5]]]}"))));
  CHECK(r.status == 0);
  CHECK(r.err.find("cross.json: section 1, contours 0 and 1 cross or touch") != std::string::npos);
  REQUIRE(fs::exists(out));
  CHECK(fs::file_size(out) > 100);
}

TEST_CASE("3D bad input: exit 2 with file, section and problem") {
  const std::string out = (scratch() / "o.off").string();
  auto rec = [&](const std::string& file) { return "reconstruct " + file + " -o " + out + " --quiet --resolution 16"; };
  bad(rec(write("offplane.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": [)" + square(0.5, 0.5, 0.1) + "]}"))),
      {"offplane.json", "section 1", "off the plane"});
  bad(rec(write("few.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": [[[0,0,0.5],[1,0,0.5],[0,0,0.5]]]})"))),
      {"few.json", "section 1", "fewer than 3"});
  // a contour that crosses itself and encloses nothing: it cannot be repaired (see the repairs below)
  bad(rec(write("line.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": [[[0,0,0.5],[1,0,0.5],[0.5,0,0.5]]]})"))),
      {"line.json", "section 1, contour 0", "crosses itself", "cannot be repaired"});
  bad(rec(write("dup3.json", sections_3d(R"({"origin": [0,0,0], "normal": [0,0,-3], "contours": []})"))),
      {"dup3.json", "sections 0 and 1"});
  bad(rec(write("zero3.json", sections_3d(R"({"origin": [0,0,0], "normal": [0,0,0], "contours": []})"))),
      {"zero3.json", "section 1", "normal is zero"});
  bad(rec(write("nan3.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": [[[0,0,0.5],[1,0,-1e999],[0,1,0.5]]]})"))),
      {"nan3.json", "section 1", "finite"});
  // .csl: counts that do not match their contents, and a file cut short
  const std::string csl = "CSLC\n2 2\n1 4 1 0 0 1 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 1 0 1 2 3\n";
  bad(rec(write("short.csl", csl)), {"short.csl", "section 1", "ends early"});
  bad(rec(write("count.csl", "CSLC\n1 2\n1 5 1 0 0 1 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 1 0 1 2 3\n")),
      {"count.csl", "section 0"});
  bad(rec(write("labels.csl", "CSLC\n1 3\n1 3 1 0 0 1 0\n0 0 0\n1 0 0\n0 1 0\n3 -1 0 1 2\n")),
      {"labels.csl", "section 0 (plane 1), contour 0", "label -1 is negative"});
  // an output folder that does not exist: refused before the work, naming the flag
  const std::string good3 = write("good3.json", sections_3d(R"({"origin": [0,0,0.5], "normal": [0,0,1], "contours": []})"));
  const std::string missing = (scratch() / "missing").string();
  bad("reconstruct " + good3 + " -o " + missing + "/o.off --quiet --resolution 16",
      {missing + "/o.off: --output: its folder " + missing + " does not exist"});
  bad("reconstruct " + good3 + " -o " + out + " --save-field " + missing + "/f.nrrd --quiet --resolution 16",
      {missing + "/f.nrrd: --save-field: its folder " + missing + " does not exist"});
  // an output that is a folder: refused, not "written as ..., not ''"
  bad("reconstruct " + good3 + " -o " + scratch().string() + " --quiet --resolution 16",
      {scratch().string() + ": --output: is a folder"});
  const std::string tet = write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  bad("slice " + tet + " --parallel 2 -o " + missing + "/s.json",
      {missing + "/s.json: --output: its folder " + missing + " does not exist"});
  // a problem of a shape read from a file names that file: the slicer's, and each of eval's two
  const std::string open = write("open.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string flipped = write("flipped.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  bad("slice " + open + " --parallel 3 -o " + (scratch() / "s.json").string(), {"open.off: section 0", "open polyline"});
  bad("eval " + tet + " " + flipped, {"flipped.off: reconstruction face 1", "inconsistently oriented"});
  bad("eval " + flipped + " " + tet, {"flipped.off: reference face 1", "inconsistently oriented"});
  const std::string flat = write("flat.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0.3 0.3 0\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  bad("eval " + flat + " " + flat, {"flat.off: reference", "zero volume"});
  bad("eval " + write("far.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e300 0\n3 0 1 2\n") + " " + flat,
      {"far.off", "vertex 2", "supported magnitude"});
}

TEST_CASE("the backend and the OpenCL device come from flags or the environment; errors name the flag") {
  const std::string good = write("env.json", good_2d), out = (scratch() / "env.wkt").string();
  const std::string rec = "reconstruct " + good + " -o " + out + " --resolution 16 --quiet";
#ifdef XSR_WITH_OPENCL
  CHECK(run_cli(rec + " --backend opencl").status == 0);
  bad(rec + " --backend opencl --device 99:0", {"--device", "no OpenCL device 99:0"});
  bad(rec + " --backend opencl", {"--device", "platform:device"}, "XSR_OPENCL_DEVICE=zero");
  // the environment picks the backend when no flag does: a bad device then matters
  bad(rec, {"--device", "42:0"}, "XSR_BACKEND=opencl XSR_OPENCL_DEVICE=42:0");
  CHECK(run_cli(rec, "XSR_OPENCL_DEVICE=42:0").status == 0);   // cpu: the device is not used
#else
  // without OpenCL the backend is a clear refusal, not a crash or a silent CPU run
  bad(rec + " --backend opencl", {"--backend", "no OpenCL"});
#endif
  bad(rec, {"--backend", "'gpu'", "cpu or opencl"}, "XSR_BACKEND=gpu");
}

TEST_CASE("several labels: one file per label beside the output; a bad label exits 2") {
  // Two unit squares side by side (labels 1 and 2) on three planes, and across them.
  std::string planes;
  for (double z : {0.2, 0.5, 0.8}) {
    const std::string Z = std::to_string(z);
    planes += std::string(planes.empty() ? "" : ",") + R"({"origin": [0, 0, )" + Z + R"(], "normal": [0, 0, 1], "contours": [
      {"points": [[0, 0, )" + Z + "], [1, 0, " + Z + "], [1, 1, " + Z + "], [0, 1, " + Z + R"(]], "label": 1},
      {"points": [[1, 0, )" + Z + "], [2, 0, " + Z + "], [2, 1, " + Z + "], [1, 1, " + Z + R"(]], "label": 2}]})";
  }
  const std::string in = write("two.json", R"({"dimension": 3, "sections": [)" + planes + "]}");
  const fs::path out = scratch() / "two.off";
  const Run r = run_cli("reconstruct " + in + " -o " + out.string() + " --resolution 24");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(fs::exists(out));
  // Each label's file holds its own square's solid: x in [0, 1] and [1, 2] (within a spacing).
  const auto [lo1, hi1] = x_range((scratch() / "two_label1.off").string());
  const auto [lo2, hi2] = x_range((scratch() / "two_label2.off").string());
  const auto [lo, hi] = x_range(out.string());
  CHECK(std::abs(lo1 - 0.0) < 0.1);
  CHECK(std::abs(hi1 - 1.0) < 0.1);
  CHECK(std::abs(lo2 - 1.0) < 0.1);
  CHECK(std::abs(hi2 - 2.0) < 0.1);
  CHECK(lo == doctest::Approx(lo1));   // the whole: both together
  CHECK(hi == doctest::Approx(hi2));
  CHECK(r.err.find("two_label2.off (label 2)") != std::string::npos);
  bad("reconstruct " + write("neg.json", R"({"dimension": 3, "sections": [{"origin": [0, 0, 0], "normal": [0, 0, 1],
      "contours": [{"points": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "label": -1}]}]})") + " -o " + out.string(),
      {"neg.json", "section 0, contour 0", "label"});
}
