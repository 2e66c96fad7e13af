// DICOM RT Structure Sets: files written here with DCMTK from the project's own slices of meshes
// (axial and oblique planes, holes, two ROIs) read back as the same sections; every refused
// file names the ROI and the contour; the command line's --roi; a reconstruction from a file.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "dcmtk/config/osconfig.h"
#include "dcmtk/dcmdata/dcdeftag.h"
#include "dcmtk/dcmdata/dcfilefo.h"
#include "dcmtk/dcmdata/dcitem.h"
#include "dcmtk/dcmdata/dcuid.h"
#include "dcmtk/oflog/oflog.h"

#include "mesh_checks.h"
#include "scratch_dir.h"
#include "sections_checks.h"
#include "test_meshes.h"
#include "xsr/core/error.h"
#include "xsr/eval/slice.h"
#include "xsr/io/mesh_io.h"
#include "xsr/io/sections_io.h"
#include "xsr/reconstruct.h"

using namespace xsr;
using test::has;
using test::input_error;
using test::ring;
using test::square;
namespace fs = std::filesystem;

namespace {

// ---- Writing RT Structure Sets with DCMTK ----------------------------------------------------

struct RtContour {
  std::string type = "CLOSED_PLANAR";
  std::string data;            // Contour Data as written (backslash-separated decimal strings)
  std::string count = "auto";  // Number of Contour Points: "auto" (the data's), "" (none), or as given
};
struct RtRoi {
  long number = 1;
  std::string name;
  std::vector<RtContour> contours;
};
struct RtFile {
  std::string sop_class = UID_RTStructureSetStorage;   // "" leaves it out
  std::string modality = "RTSTRUCT";                   // "" leaves it out
  std::vector<RtRoi> rois;
  E_TransferSyntax xfer = EXS_LittleEndianExplicit;
};

// Shortest text that reads back to the same double; `digits` > 0: that many significant digits
// (a DICOM DS value holds at most 16 characters).
std::string ds(double x, int digits = 0) {
  char buf[64];
  const auto r = digits > 0 ? std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, digits)
                            : std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string contour_data(const Points<3>& P, int digits = 0) {
  std::string s;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int a = 0; a < 3; ++a) s += (s.empty() ? "" : "\\") + ds(P(i, a), digits);
  return s;
}

RtContour closed(const Points<3>& P, int digits = 0) {
  RtContour c;
  c.data = contour_data(P, digits);
  return c;
}

fs::path scratch() {
  static const test::ScratchDir dir("xsr_tests_rtstruct");
  return dir.path();
}

void put(DcmItem* item, const DcmTagKey& tag, const std::string& value) {
  REQUIRE(item->putAndInsertString(DcmTag(tag), value.c_str()).good());
}

// Writes the file with DCMTK (preamble and meta header, then the data set) and returns its path.
std::string write_rt(const std::string& file, const RtFile& f) {
  DcmFileFormat ff;
  DcmDataset* d = ff.getDataset();
  if (!f.sop_class.empty()) put(d, DCM_SOPClassUID, f.sop_class);
  put(d, DCM_SOPInstanceUID, "1.2.826.0.1.3680043.9.7307.1.1");
  if (!f.modality.empty()) put(d, DCM_Modality, f.modality);
  put(d, DCM_StructureSetLabel, "xsr test");
  for (const RtRoi& r : f.rois) {
    DcmItem* def = nullptr;
    REQUIRE(d->findOrCreateSequenceItem(DCM_StructureSetROISequence, def, -2).good());
    put(def, DCM_ROINumber, std::to_string(r.number));
    put(def, DCM_ROIName, r.name);
    DcmItem* set = nullptr;
    REQUIRE(d->findOrCreateSequenceItem(DCM_ROIContourSequence, set, -2).good());
    put(set, DCM_ReferencedROINumber, std::to_string(r.number));
    for (const RtContour& c : r.contours) {
      DcmItem* ci = nullptr;
      REQUIRE(set->findOrCreateSequenceItem(DCM_ContourSequence, ci, -2).good());
      put(ci, DCM_ContourGeometricType, c.type);
      std::string count = c.count;
      if (count == "auto") {
        std::size_t values = c.data.empty() ? 0 : 1;
        for (char ch : c.data) values += ch == '\\';
        count = std::to_string(values / 3);
      }
      if (!count.empty()) put(ci, DCM_NumberOfContourPoints, count);
      put(ci, DCM_ContourData, c.data);
    }
  }
  const std::string path = (scratch() / file).string();
  const OFCondition c = ff.saveFile(path.c_str(), f.xfer);
  INFO(c.text());
  REQUIRE(c.good());
  return path;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- Sections to compare ---------------------------------------------------------------------


Section<3> plane(const Vec<3>& o, const Vec<3>& n) {
  Section<3> s;
  s.origin = o;
  s.normal = n.normalized();
  return s;
}

// Axial planes z = const and oblique ones (random_planes) through the mesh's box.
std::vector<Section<3>> mixed_planes(const TriangleMesh& m, int axial, int oblique, unsigned seed) {
  Box<3> b;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) b.extend(m.V.row(i).transpose());
  std::vector<Section<3>> p;
  for (int k = 0; k < axial; ++k) {
    const double t = (k + 0.5) / axial;
    p.push_back(plane(Vec<3>(0, 0, b.min().z() + (0.1 + 0.8 * t) * b.sizes().z()), Vec<3>(0, 0, 1)));
  }
  for (const Section<3>& s : random_planes<3>(b, oblique, seed)) p.push_back(s);
  return p;
}

// The sections of the mesh that meet it (an RT Structure Set holds no empty plane).
Sections<3> cut(const TriangleMesh& m, const std::vector<Section<3>>& planes) {
  Sections<3> s = slice_mesh(m, planes), out;
  for (Section<3>& sec : s.sections)
    if (!sec.contours.empty()) out.sections.push_back(std::move(sec));
  return out;
}

RtRoi roi_of(long number, const std::string& name, const Sections<3>& s, int digits = 0) {
  RtRoi r;
  r.number = number;
  r.name = name;
  for (const Section<3>& sec : s.sections)
    for (const Points<3>& P : sec.contours) r.contours.push_back(closed(P, digits));
  return r;
}

// Same planes (normals up to sign, each origin on the other's plane) within tol, same contours
// in the same order with the same points within tol.
void check_same(const Sections<3>& got, const Sections<3>& want, double tol) {
  REQUIRE(got.sections.size() == want.sections.size());
  for (std::size_t k = 0; k < want.sections.size(); ++k) {
    INFO("section ", k);
    const Section<3>& g = got.sections[k];
    const Section<3>& w = want.sections[k];
    CHECK(std::abs(g.normal.norm() - 1) < 1e-14);
    CHECK(std::abs(std::abs(g.normal.dot(w.normal.normalized())) - 1) < tol);
    CHECK(g.normal.cross(w.normal.normalized()).norm() < tol);
    CHECK(std::abs(w.normal.normalized().dot(g.origin - w.origin)) < tol);
    CHECK(std::abs(g.normal.dot(w.origin - g.origin)) < tol);
    REQUIRE(g.contours.size() == w.contours.size());
    for (std::size_t c = 0; c < w.contours.size(); ++c) {
      REQUIRE(g.contours[c].rows() == w.contours[c].rows());
      CHECK((g.contours[c] - w.contours[c]).cwiseAbs().maxCoeff() < tol);
    }
  }
}

// A sphere of radius r (1) with a spherical cavity of radius r/2: planes through the cavity cut
// an outer ring and a hole.
TriangleMesh hollow_sphere(double r = 1.0) {
  const TriangleMesh outer = test::icosphere(3, r), inner = test::icosphere(2, 0.5 * r);
  TriangleMesh m;
  m.V.resize(outer.V.rows() + inner.V.rows(), 3);
  m.V << outer.V, inner.V;
  m.F.resize(outer.F.rows() + inner.F.rows(), 3);
  m.F.topRows(outer.F.rows()) = outer.F;
  for (Eigen::Index f = 0; f < inner.F.rows(); ++f)   // the cavity's faces point inwards
    m.F.row(outer.F.rows() + f) << inner.F(f, 0) + outer.V.rows(), inner.F(f, 2) + outer.V.rows(),
        inner.F(f, 1) + outer.V.rows();
  return m;
}

// DCMTK's own diagnostics of broken files (its logger prints them on stderr) off while alive.
struct QuietDcmtk {
  OFLogger log = OFLog::getLogger("dcmtk.dcmdata");
  QuietDcmtk() { log.setLogLevel(OFLogger::OFF_LOG_LEVEL); }
  ~QuietDcmtk() { log.setLogLevel(OFLogger::WARN_LOG_LEVEL); }
};

const std::vector<std::string> kNoWarnings;
struct Warnings {
  std::vector<std::string> list;
  WarningCallback callback() {
    return [this](const std::string& m) { list.push_back(m); };
  }
};

}  // namespace

TEST_CASE("rtstruct: a sphere cut by axial and oblique planes reads back as the same sections") {
  const TriangleMesh sphere = test::icosphere(3);
  const Sections<3> want = cut(sphere, mixed_planes(sphere, 5, 4, 7));
  REQUIRE(want.sections.size() >= 8);
  for (E_TransferSyntax xfer : {EXS_LittleEndianExplicit, EXS_LittleEndianImplicit, EXS_BigEndianExplicit}) {
    INFO("transfer syntax ", int(xfer));
    RtFile f;
    f.rois.push_back(roi_of(3, "Sphere", want));
    f.xfer = xfer;
    const std::string path = write_rt("sphere.dcm", f);
    Warnings w;
    const Sections<3> got = read_rtstruct(path, "", w.callback());
    CHECK(w.list == kNoWarnings);
    CHECK(got.source == path);
    CHECK(!got.domain.has_value());
    check_same(got, want, 1e-9);
    // The same through the format dispatch, and from the bytes.
    check_same(read_sections<3>(path, w.callback()), want, 1e-9);
    const AnySections any = read_any_sections(path, w.callback(), "Sphere");
    CHECK(any.dimension == 3);
    CHECK(any.s3.source == path);
    check_same(any.s3, want, 1e-9);
    check_same(parse_rtstruct(bytes_of(path), "mem.dcm", "3", w.callback()), want, 1e-9);
  }
}

// A deflated file's elements can be longer than the file, and an explicit-VR file stores a
// Contour Data longer than 64 KiB (DS's length field) as UN: both read all the same.
TEST_CASE("rtstruct: long contours: deflated, and stored as UN") {
  for (const int points : {3000, 5000}) {
    INFO(points, " points");
    Sections<3> want;
    Section<3> s;
    s.normal = Vec<3>(0, 0, 1);
    s.origin = Vec<3>(0, 0, 2.5);
    Points<3> P(points, 3);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const double t = 2 * M_PI * double(i) / double(P.rows());
      P.row(i) << std::round(1e3 * std::cos(t)) / 1e3, std::round(1e3 * std::sin(t)) / 1e3, 2.5;
    }
    s.contours.push_back(P);
    want.sections.push_back(s);
    RtFile f;
    f.rois.push_back(roi_of(1, "Disc", want));
    const std::size_t data = f.rois[0].contours[0].data.size();
    for (E_TransferSyntax xfer : {EXS_DeflatedLittleEndianExplicit, EXS_LittleEndianExplicit}) {
      f.xfer = xfer;
      const std::string path = write_rt("long.dcm", f);
      check_same(read_rtstruct(path), want, 1e-12);
      if (xfer == EXS_DeflatedLittleEndianExplicit) {
        CHECK(fs::file_size(path) < data);
        const std::string b = bytes_of(path);
        CHECK(has(input_error([&] { parse_rtstruct(b.substr(0, b.size() - 100), "cut.dcm"); }),
                  "cut.dcm: not a readable DICOM file: its deflated data set is broken"));
      }
    }
  }
}

TEST_CASE("rtstruct: contours on one plane form one section, holes as inner contours (even-odd)") {
  const TriangleMesh m = hollow_sphere();
  const Sections<3> want = cut(m, mixed_planes(m, 4, 3, 5));
  int holes = 0;
  for (const Section<3>& s : want.sections) holes += s.contours.size() == 2;
  REQUIRE(holes >= 3);   // planes through the cavity: ring and hole
  RtFile f;
  f.rois.push_back(roi_of(1, "Shell", want));
  const Sections<3> got = read_rtstruct(write_rt("hollow.dcm", f));
  check_same(got, want, 1e-9);
}

TEST_CASE("rtstruct: data in millimetres with 16-character decimal strings, far from the origin") {
  TriangleMesh m = test::icosphere(3, 40.0);
  m.V.rowwise() += Eigen::RowVector3d(-120.5, 233.25, -801.0);
  const Sections<3> want = cut(m, mixed_planes(m, 6, 3, 11));
  RtFile f;
  f.rois.push_back(roi_of(2, "GTV", want, 10));   // "-1.234567891e-05", "-801.0000001": at most 16 characters
  Warnings w;
  const Sections<3> got = read_rtstruct(write_rt("mm.dcm", f), "GTV", w.callback());
  CHECK(w.list == kNoWarnings);   // rounding to 10 digits moves points far less than 1e-6 of the diagonal
  check_same(got, want, 1e-9 * 80 * std::sqrt(3.0) * 10);
}

TEST_CASE("rtstruct: two ROIs: --roi by name or number; without it each ROI is a label, its number") {
  const TriangleMesh big = test::icosphere(3), small = test::icosphere(2, 0.4);
  const Sections<3> a = cut(big, mixed_planes(big, 3, 2, 1)), b = cut(small, mixed_planes(small, 2, 1, 2));
  RtFile f;
  f.rois.push_back(roi_of(1, "Body", a));
  f.rois.push_back(roi_of(7, "Lesion", b));
  f.rois.push_back(RtRoi{9, "Empty", {}});
  const std::string path = write_rt("two.dcm", f);

  const std::vector<RtstructRoi> rois = rtstruct_rois(path);
  REQUIRE(rois.size() == 3);
  CHECK(rois[0].number == 1);
  CHECK(rois[0].name == "Body");
  CHECK(rois[0].contours == a.sections.size());   // one contour per section here
  CHECK(rois[1].number == 7);
  CHECK(rois[1].name == "Lesion");
  CHECK(rois[1].contours == b.sections.size());
  CHECK(rois[2].contours == 0);

  check_same(read_rtstruct(path, "Body"), a, 1e-9);
  check_same(read_rtstruct(path, "1"), a, 1e-9);
  check_same(read_rtstruct(path, "Lesion"), b, 1e-9);
  check_same(read_rtstruct(path, " 7 "), b, 1e-9);
  CHECK(read_rtstruct(path, "Lesion").sections.at(0).labels.empty());   // one ROI: no labels

  // No ROI: both, each contour labelled with its ROI's number (the planes differ here: the
  // Body's sections, then the Lesion's); the ROI without contours is left out with a warning.
  Warnings w;
  const Sections<3> both = read_rtstruct(path, "", w.callback());
  REQUIRE(w.list.size() == 1);
  CHECK(w.list[0] == path + ": 1 ROI bounds no region and is left out: ROI 'Empty' (number 9) (no contours)");
  Sections<3> want = a;
  for (const Section<3>& sec : b.sections) want.sections.push_back(sec);
  check_same(both, want, 1e-9);
  for (std::size_t k = 0; k < both.sections.size(); ++k)
    CHECK(test::labels_of(both.sections[k]) == std::vector<int>(both.sections[k].contours.size(), k < a.sections.size() ? 1 : 7));
  std::string m = input_error([&] { read_rtstruct(write_rt("empty.dcm", RtFile{UID_RTStructureSetStorage, "RTSTRUCT",
                                                                              {RtRoi{9, "Empty", {}}, RtRoi{3, "", {}}}})); });
  CHECK(has(m, "empty.dcm: none of the RT Structure Set's 2 ROIs bounds a region: ROI 'Empty' (number 9) (no contours), "
               "ROI number 3 (no contours)"));
  m = input_error([&] { read_rtstruct(path, "Liver"); });
  CHECK(has(m, "no ROI named or numbered 'Liver'"));
  CHECK(has(m, "7 'Lesion'"));
  CHECK(has(input_error([&] { read_rtstruct(path, "4"); }), "no ROI named or numbered '4'"));
  CHECK(has(input_error([&] { read_rtstruct(path, "Empty"); }), "ROI 'Empty' (number 9): the ROI has no contours"));
}

// A body and an organ inside it cut by the same axial planes: the organ's contours join the
// body's sections, labelled with the ROI numbers, and the organ is its own material there.
TEST_CASE("rtstruct: ROIs on the same planes share sections, each contour labelled with its ROI number") {
  TriangleMesh organ = test::icosphere(2, 0.35);
  organ.V.rowwise() += Eigen::RowVector3d(0.2, -0.1, 0.05);
  const TriangleMesh body = test::icosphere(3);
  std::vector<Section<3>> planes;
  for (double z : {-0.6, -0.2, 0.1, 0.3, 0.7}) planes.push_back(plane(Vec<3>(0, 0, z), Vec<3>(0, 0, 1)));
  const Sections<3> b = cut(body, planes), o = cut(organ, planes);
  REQUIRE(b.sections.size() == 5);
  REQUIRE(o.sections.size() == 3);   // z = -0.2, 0.1, 0.3
  RtFile f;
  f.rois.push_back(roi_of(4, "Body", b));
  f.rois.push_back(RtRoi{5, "Marker", {}});
  f.rois.back().contours.push_back(closed(ring({{0, 0, 0}})));
  f.rois.back().contours.back().type = "POINT";
  f.rois.push_back(roi_of(12, "Liver", o));
  const std::string path = write_rt("shared.dcm", f);
  Warnings w;
  const Sections<3> s = read_rtstruct(path, "", w.callback());
  REQUIRE(w.list.size() == 1);
  CHECK(has(w.list[0], "shared.dcm: 1 ROI bounds no region and is left out: ROI 'Marker' (number 5) (points or open "
                       "contours only)"));
  REQUIRE(s.sections.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    INFO("section ", k);
    const Section<3>& sec = s.sections[k];
    const bool shared = k >= 1 && k <= 3;
    REQUIRE(sec.contours.size() == (shared ? 2u : 1u));
    CHECK(test::labels_of(sec) == (shared ? std::vector<int>{4, 12} : std::vector<int>{4}));
    CHECK(std::abs(sec.normal.dot(Vec<3>(0, 0, 1))) == doctest::Approx(1.0));
    CHECK((sec.contours[0] - b.sections[k].contours[0]).cwiseAbs().maxCoeff() < 1e-9);
    const double z = sec.origin.z();
    CHECK(test::label_at(sec, Vec<3>(-0.5, 0.4, z)) == 4);
    if (shared) {
      CHECK((sec.contours[1] - o.sections[k - 1].contours[0]).cwiseAbs().maxCoeff() < 1e-9);
      CHECK(test::label_at(sec, Vec<3>(0.2, -0.1, z)) == 12);
    }
  }
  // The names of the labels.
  const std::vector<RtstructRoi> rois = rtstruct_rois(path);
  REQUIRE(rois.size() == 3);
  CHECK((rois[2].number == 12 && rois[2].name == "Liver"));
  // Picking one ROI: its sections alone, without labels.
  const Sections<3> liver = read_rtstruct(path, "Liver");
  check_same(liver, o, 1e-9);
  for (const Section<3>& sec : liver.sections) CHECK(sec.labels.empty());
  CHECK(has(input_error([&] { read_rtstruct(path, "Marker"); }), "ROI 'Marker' (number 5), contour 0: not closed"));
}

TEST_CASE("rtstruct: reading every ROI, ROI numbers must be labels (1 to 65535); one ROI left is read without labels") {
  for (const long number : {0L, -3L, 65536L}) {
    INFO("ROI number ", number);
    RtFile f;
    f.rois.push_back(RtRoi{2, "A", {closed(square(0, 0, 1, 0))}});
    f.rois.push_back(RtRoi{number, "B", {closed(square(0, 0, 2, 0))}});
    const std::string path = write_rt("numbers.dcm", f);
    const std::string m = input_error([&] { read_rtstruct(path); });
    CHECK(has(m, "numbers.dcm: ROI 'B' (number " + std::to_string(number) + "): its ROI Number " +
                     std::to_string(number) + " cannot be its label"));
    CHECK(has(m, "1 to 65535"));
    CHECK(read_rtstruct(path, "B").sections.size() == 1);   // picked, the number is no label
  }
  // Two ROIs of which one bounds no region: the other, without labels.
  RtFile f;
  f.rois.push_back(RtRoi{2, "A", {closed(square(0, 0, 1, 0))}});
  f.rois.push_back(RtRoi{3, "B", {}});
  Warnings w;
  const Sections<3> s = read_rtstruct(write_rt("one_left.dcm", f), "", w.callback());
  CHECK(w.list.size() == 1);
  REQUIRE(s.sections.size() == 1);
  CHECK(s.sections[0].labels.empty());
}

TEST_CASE("rtstruct: each refused contour names the ROI, the contour and the problem") {
  const Points<3> sq = square(0, 0, 10, 5);
  auto file_with = [&](const RtContour& bad) {
    RtFile f;
    RtRoi r{4, "PTV", {closed(sq), bad, closed(square(1, 2, 3, 7))}};
    f.rois.push_back(r);
    return write_rt("bad.dcm", f);
  };
  auto err = [&](const RtContour& bad) { return input_error([&] { read_rtstruct(file_with(bad)); }); };
  const std::string where = ": ROI 'PTV' (number 4), contour 1: ";
  std::string m;

  Points<3> lifted = square(0, 0, 10, 6);
  lifted(2, 2) += 0.5;   // one corner half a millimetre off the others' plane
  m = err(closed(lifted));
  CHECK(has(m, "bad.dcm" + where + "not planar: its points are up to 0.1"));
  CHECK(has(m, "tolerance"));

  RtContour open = closed(sq);
  for (const char* type : {"OPEN_PLANAR", "OPEN_NONPLANAR", "POINT"}) {
    open.type = type;
    m = err(open);
    CHECK(has(m, where + "not closed: its Contour Geometric Type is " + type));
  }
  open.type = "CURVED";
  CHECK(has(err(open), where + "unknown Contour Geometric Type 'CURVED'"));

  RtContour count;
  count.data = "0\\0\\5\\1\\0\\5\\1\\1\\5\\0";
  CHECK(has(err(count), where + "its Contour Data holds 10 numbers, not a multiple of 3"));
  count.data = "0\\0\\5\\1\\0\\5";
  CHECK(has(err(count), where + "it has 2 points; a closed contour needs at least 3"));
  count.data = "";
  count.count = "";
  CHECK(has(err(count), where + "it has 0 points"));
  count.data = "0\\0\\5\\1\\0\\5\\1\\1\\5\\0\\0\\5";   // a triangle with its first point repeated at the end
  CHECK(err(count).empty());
  count.data = "0\\0\\5\\1\\0\\5\\0\\0\\5";            // two points and the first again
  CHECK(has(err(count), where + "it has 2 points"));

  RtContour nonfinite = closed(sq);
  for (const char* v : {"nan", "inf", "1e999", "-INF"}) {
    nonfinite.data = std::string("0\\0\\5\\1\\0\\5\\1\\") + v + "\\5";
    CHECK(has(err(nonfinite), where + "Contour Data value 7 is not a finite number ('" + v + "')"));
  }
  nonfinite.data = "0\\0\\5\\1\\0\\5\\1\\1\\abc";
  CHECK(has(err(nonfinite), where + "Contour Data value 8 is not a number ('abc')"));

  RtContour line;
  line.data = "0\\0\\5\\1\\0\\5\\2\\0\\5\\3\\0\\5";
  CHECK(has(err(line), where + "its 4 points lie on one line"));
}

TEST_CASE("rtstruct: files that are not RT Structure Sets are refused by name") {
  RtFile f;
  f.rois.push_back(RtRoi{1, "A", {closed(square(0, 0, 1, 0))}});
  RtFile ct = f;
  ct.sop_class = UID_CTImageStorage;
  std::string m = input_error([&] { read_rtstruct(write_rt("ct.dcm", ct)); });
  CHECK(has(m, "ct.dcm: not an RT Structure Set: its SOP Class UID is 1.2.840.10008.5.1.4.1.1.2"));
  CHECK(has(m, "(CTImageStorage)"));
  RtFile modality = f;
  modality.modality = "CT";
  CHECK(has(input_error([&] { read_rtstruct(write_rt("m.dcm", modality)); }), "its Modality is 'CT', not 'RTSTRUCT'"));
  RtFile neither = f;
  neither.sop_class = neither.modality = "";
  CHECK(has(input_error([&] { read_rtstruct(write_rt("n.dcm", neither)); }), "neither a SOP Class UID nor a Modality"));
  RtFile only_modality = f;   // no SOP Class UID, but the modality says it
  only_modality.sop_class = "";
  CHECK(read_rtstruct(write_rt("mod.dcm", only_modality)).sections.size() == 1);

  const QuietDcmtk quiet;
  CHECK(has(input_error([] { parse_rtstruct("", "e.dcm"); }), "e.dcm: not a DICOM file: it is empty"));
  m = input_error([] { parse_rtstruct("{\"dimension\": 3, \"sections\": []}", "j.dcm"); });
  CHECK(has(m, "j.dcm: not a"));
  const std::string good = bytes_of(write_rt("good.dcm", f));
  for (std::size_t cut : {std::size_t(100), std::size_t(140), good.size() / 2, good.size() - 3}) {
    INFO("cut at ", cut, " of ", good.size());
    CHECK(has(input_error([&] { parse_rtstruct(good.substr(0, cut), "t.dcm"); }), "t.dcm: not a"));
  }
  // An element that declares 4 GiB in a 1.5 KiB file (found by the fuzzer): refused without
  // allocating what it declares.
  const std::string huge = std::string(XSR_SOURCE_DIR) + "/tests/fuzz/corpus/rtstruct/regression_huge_length.dcm";
  CHECK(has(input_error([&] { read_rtstruct(huge); }), "regression_huge_length.dcm: not a readable DICOM file"));
  CHECK(has(input_error([] { rtstruct_rois("/nonexistent/x.dcm"); }), "/nonexistent/x.dcm: cannot read"));
  CHECK(has(input_error([] { parse_rtstruct_rois("DICM", "d.dcm"); }), "d.dcm: not a"));

  // An ROI for a format without ROIs.
  const std::string json = (scratch() / "a.json").string();
  std::ofstream(json) << "{\"dimension\": 3, \"sections\": []}";
  CHECK(has(input_error([&] { read_any_sections(json, print_warning, "Body"); }), "a.json: roi: an ROI is picked"));
}

TEST_CASE("rtstruct: tolerances: near-planar points are projected with a warning, duplicate closing points dropped") {
  // Two contours of one axial slice, one of them 4e-6 of the diagonal above the other: one
  // section, the points projected (by half of that), a warning; a contour further off is a section of its own.
  const double diag = std::sqrt(20.0 * 20 * 2 + 2.0 * 2);   // the box of the points below
  Points<3> a = square(0, 0, 3, 0), b = square(-6, -6, 2, 4e-6 * diag), c = square(6, 6, 2, 2e-3 * diag);
  Points<3> a_closed(5, 3);
  a_closed << a, a.row(0);
  Points<3> far = square(-10, 10, 0.5, 2.0);   // sets the extent
  far.row(0) = Eigen::RowVector3d(10, -10, 2.0);
  RtFile f;
  RtContour ca = closed(a_closed);
  ca.count = "7";   // wrong: a warning, the data is read
  f.rois.push_back(RtRoi{1, "", {ca, closed(b), closed(c), closed(far)}});
  Warnings w;
  const Sections<3> s = read_rtstruct(write_rt("tol.dcm", f), "", w.callback());
  REQUIRE(s.sections.size() == 3);
  CHECK(s.sections[0].contours.size() == 2);
  CHECK(s.sections[0].contours[0].rows() == 4);   // the repeated first point is dropped
  CHECK(s.sections[1].contours.size() == 1);
  CHECK(s.sections[2].contours.size() == 1);
  CHECK(s.sections[0].normal.isApprox(Vec<3>(0, 0, 1), 1e-12));
  for (const Points<3>& P : s.sections[0].contours)
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      CHECK(std::abs(s.sections[0].normal.dot(P.row(i).transpose() - s.sections[0].origin)) < 1e-12);
  INFO((w.list.empty() ? std::string() : w.list[0]));
  REQUIRE(w.list.size() == 2);
  CHECK(has(w.list[0], "tol.dcm: ROI number 1, contour 0: Number of Contour Points is '7' but its Contour Data holds 5"));
  CHECK(has(w.list[1], "tol.dcm: ROI number 1: 8 points were off their section's plane"));
}

TEST_CASE("rtstruct: a DICOM file without the .dcm extension is recognised by its preamble") {
  const TriangleMesh sphere = test::icosphere(2);
  const Sections<3> want = cut(sphere, mixed_planes(sphere, 2, 2, 3));
  RtFile f;
  f.rois.push_back(roi_of(1, "S", want));
  const std::string dcm = write_rt("RS.1.2.826.0.1", f);
  const AnySections a = read_any_sections(dcm);
  CHECK(a.dimension == 3);
  check_same(a.s3, want, 1e-9);
}

// The volume of the sliced shape, within a few per cent: the surface between the planes is
// interpolated (about 0.97 of a sphere from five planes at resolution 48, tests/reconstruct.cpp;
// here nine planes, six of them axial).
TEST_CASE("rtstruct: a reconstruction from an RT Structure Set is closed with the sphere's volume") {
  TriangleMesh sphere = test::icosphere(4, 30.0);
  sphere.V.rowwise() += Eigen::RowVector3d(5, -12, 140);
  const Sections<3> want = cut(sphere, mixed_planes(sphere, 6, 3, 13));
  RtFile f;
  f.rois.push_back(roi_of(1, "Body", want, 12));
  f.rois.push_back(RtRoi{2, "Other", {closed(square(0, 0, 1, 0))}});
  const Sections<3> s = read_rtstruct(write_rt("recon.dcm", f), "Body");
  Options o;
  o.resolution = 40;
  o.warning = [](const std::string&) {};
  const Result<3> r = reconstruct<3>(s, o);
  const TriangleMesh rec = test::mesh_of(r);
  CHECK(test::closed_oriented_manifold(rec));
  CHECK(test::euler_characteristic(rec) == 2);
  CHECK(test::mesh_volume(rec) / test::mesh_volume(sphere) == doctest::Approx(1.0).epsilon(0.05));
}

namespace {
struct Run { int status; std::string err; };
Run xsr_cli(const std::string& args) {
  const std::string err = (scratch() / "stderr.txt").string();
  const int raw = std::system((std::string(XSR_BINARY) + " " + args + " > /dev/null 2> " + err).c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, bytes_of(err)};
}
}  // namespace

TEST_CASE("rtstruct: the command line's --roi") {
  const TriangleMesh big = test::icosphere(3), small = test::icosphere(2, 0.4);
  RtFile f;
  f.rois.push_back(roi_of(1, "Body", cut(big, mixed_planes(big, 3, 2, 1))));
  f.rois.push_back(roi_of(12, "Lesion", cut(small, mixed_planes(small, 2, 2, 2))));
  const std::string in = write_rt("cli.dcm", f), out = (scratch() / "cli.off").string();
  const fs::path body = scratch() / "cli_label1.off", lesion = scratch() / "cli_label12.off";
  // The largest distance of the output's vertices from the origin: 1 for the body, 0.4 for the lesion.
  auto reach = [&](const std::string& mesh) { return read_mesh(mesh).V.rowwise().norm().maxCoeff(); };
  // Without --roi, every ROI as a label (its ROI Number): one file per label beside the whole.
  Run r = xsr_cli("reconstruct " + in + " -o " + out + " --resolution 16 --quiet");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(!has(r.err, "holds 2 ROIs"));
  REQUIRE(fs::exists(body));
  REQUIRE(fs::exists(lesion));
  CHECK(reach(body.string()) > 0.8);
  CHECK(reach(lesion.string()) < 0.6);
  // --roi by name, then by number: that ROI alone, no label files.
  for (const auto& [roi, near, far] : {std::tuple<const char*, double, double>{"Lesion", 0.0, 0.6}, {"1", 0.8, 1.3}}) {
    CAPTURE(roi);
    for (const fs::path& p : {fs::path(out), body, lesion}) fs::remove(p);
    r = xsr_cli("reconstruct " + in + " -o " + out + " --resolution 16 --quiet --roi " + roi);
    CHECK(r.status == 0);
    REQUIRE(fs::exists(out));
    CHECK(!fs::exists(body));
    CHECK(!fs::exists(lesion));
    const double d = reach(out);
    CHECK(d > near);
    CHECK(d < far);
  }
  r = xsr_cli("reconstruct " + in + " -o " + out + " --resolution 16 --quiet --roi 5");
  CHECK(r.status == 2);
  CHECK(has(r.err, "no ROI named or numbered '5'"));
  r = xsr_cli("eval " + out + " " + out + " --sections " + in + " --roi Body");
  CHECK(r.status == 0);
  r = xsr_cli("eval " + out + " " + out + " --roi Body");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--roi: picks the ROI of --sections"));

  const std::string json = (scratch() / "cube.json").string();
  std::ofstream(json) << "{\"dimension\": 3, \"sections\": [{\"origin\": [0,0,0], \"normal\": [0,0,1], "
                         "\"contours\": [[[0,0,0],[1,0,0],[0,1,0]]]}]}";
  r = xsr_cli("reconstruct " + json + " -o " + out + " --quiet --roi Body");
  CHECK(r.status == 2);
  CHECK(has(r.err, "error: " + json + ": --roi: an ROI is picked in a DICOM RT Structure Set (.dcm) only"));

  RtFile open;
  RtContour c = closed(square(0, 0, 1, 0));
  c.type = "OPEN_PLANAR";
  open.rois.push_back(RtRoi{3, "Wire", {c}});
  r = xsr_cli("reconstruct " + write_rt("open.dcm", open) + " -o " + out + " --quiet");
  CHECK(r.status == 2);
  CHECK(has(r.err, "open.dcm: ROI 'Wire' (number 3), contour 0: not closed"));
}

// The seeds of the fuzzer (tests/fuzz/corpus/rtstruct), a tool rather than a test, so skipped
// unless asked for: XSR_RTSTRUCT_SEEDS=tests/fuzz/corpus/rtstruct build/bin/xsr_tests
// -tc='*seeds*' --no-skip. Each is under the fuzzer's 4096 bytes.
TEST_CASE("rtstruct: fuzz seeds" * doctest::skip()) {
  const char* dir = std::getenv("XSR_RTSTRUCT_SEEDS");
  REQUIRE_MESSAGE(dir, "XSR_RTSTRUCT_SEEDS names the folder to write the seeds into");
  const fs::path out(dir);
  fs::create_directories(out);
  auto save = [&](const std::string& name, const RtFile& f) {
    const std::string p = write_rt(name, f);
    const std::string b = bytes_of(p);
    CHECK(b.size() <= 4096);
    std::ofstream(out / name, std::ios::binary) << b;
  };
  const TriangleMesh oct = test::icosphere(0);
  RtFile f;
  f.rois.push_back(roi_of(1, "Ball", cut(oct, mixed_planes(oct, 2, 1, 4)), 8));
  save("ball.dcm", f);
  f.xfer = EXS_LittleEndianImplicit;
  save("ball_implicit.dcm", f);
  RtFile two;
  two.rois.push_back(RtRoi{1, "Ring", {closed(square(0, 0, 2, 1)), closed(square(0, 0, 1, 1))}});
  two.rois.push_back(RtRoi{2, "Cut", {closed(square(0, 0, 1, 0)), closed(square(0.2, 0, 1, 1))}});
  save("two_rois.dcm", two);
  RtFile bad;
  RtContour open = closed(square(0, 0, 1, 0));
  open.type = "OPEN_PLANAR";
  RtContour odd;
  odd.data = "0\\0\\0\\1\\0\\0\\1\\1";
  bad.rois.push_back(RtRoi{5, "Bad", {closed(square(0, 0, 1, 0)), open, odd}});
  save("bad.dcm", bad);
  // Labels: two ROIs sharing a plane, a marker left out, and an ROI number that is no label.
  RtFile labels;
  labels.rois.push_back(RtRoi{3, "Body", {closed(square(0, 0, 2, 0)), closed(square(0, 0, 2, 1))}});
  labels.rois.push_back(RtRoi{8, "Organ", {closed(square(0.5, 0, 0.5, 1)), closed(square(0.5, 0, 0.25, 1))}});
  labels.rois.push_back(RtRoi{9, "Marker", {open}});
  labels.rois.back().contours[0].type = "POINT";
  save("labels.dcm", labels);
  labels.rois.push_back(RtRoi{0, "Zero", {closed(square(0, 0, 1, 0))}});
  save("labels_zero.dcm", labels);
}
