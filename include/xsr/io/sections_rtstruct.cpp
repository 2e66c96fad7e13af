// DICOM RT Structure Sets (RTSTRUCT) as 3D sections: docs/formats.md. The only source that
// includes DCMTK (its dcmdata module): DICOM parsing stays in this one translation unit.
// Without a chosen ROI every ROI that bounds a region is read, each as a label: its ROI Number
// (3006,0022), so a contour's label names its ROI (rtstruct_rois gives the names).
#include "xsr/io/sections_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <zlib.h>

#include "dcmtk/config/osconfig.h"
#include "dcmtk/dcmdata/dcdatset.h"
#include "dcmtk/dcmdata/dcdeftag.h"
#include "dcmtk/dcmdata/dcdict.h"
#include "dcmtk/dcmdata/dcelem.h"
#include "dcmtk/dcmdata/dcfilefo.h"
#include "dcmtk/dcmdata/dcistrma.h"
#include "dcmtk/dcmdata/dcitem.h"
#include "dcmtk/dcmdata/dcsequen.h"
#include "dcmtk/dcmdata/dcuid.h"

#include "xsr/core/error.h"
#include "xsr/io/text_io.h"

namespace xsr {
namespace {

using detail::num;

// Contours on one plane: within this fraction of the diagonal of the points of the ROIs read (the error
// threshold for a contour's own flatness, and the grouping tolerance).
constexpr double kPlanarTolerance = 1e-4;
// Projection onto the section's plane warns above this fraction of the diagonal (as .csl).
constexpr double kProjectionWarning = 1e-6;
// Reading every ROI, each ROI's label is its ROI Number: 1 to this.
constexpr long kMaxRoiLabel = 65535;

std::string str(const char* s, std::size_t n) { return s ? std::string(s, n) : std::string(); }

// DICOM pads strings with spaces (and UIDs with a NUL): value without them at either end.
std::string trimmed(const std::string& s) {
  const auto pad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  std::size_t b = 0, e = s.size();
  while (b < e && pad(s[b])) ++b;
  while (e > b && pad(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// A string element's raw value (all of its values, backslash-separated), trimmed; false when the
// item has no such element or it is not a string.
bool get_string(DcmItem* item, const DcmTagKey& tag, std::string& out) {
  const char* v = nullptr;
  Uint32 n = 0;
  if (item->findAndGetString(tag, v, n).bad()) return false;
  out = trimmed(str(v, n));
  return true;
}

// The first value of a multi-valued string ("a\b" -> "a").
std::string first_value(const std::string& s) { return trimmed(s.substr(0, s.find('\\'))); }

bool parse_long(const std::string& text, long& v) {
  const std::string t = trimmed(text);
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return b != e && r.ec == std::errc() && r.ptr == e;
}

// ---- Reading the bytes ----------------------------------------------------------------------
//
// DCMTK 3.6.7 allocates an element's value at the length its header declares before reading it,
// so a few broken bytes that declare 4 GiB would allocate 4 GiB. It does not when the stream can
// make a factory that reads the value later: values longer than maxReadLength are then skipped
// (a value that runs past the end fails the parse) and read on first access, when they are known
// to be in the bytes. DCMTK's own memory stream (DcmInputBufferStream) has no factory; this one
// has. A deflated data set is inflated here (zlib, bounded), so that it is read from memory too.

// The bytes, read from the start (skipping where DCMTK asks).
class MemoryProducer : public DcmProducer {
 public:
  MemoryProducer(const char* data, offile_off_t size) : data_(data), size_(size) {}
  OFBool good() const override { return OFTrue; }
  OFCondition status() const override { return EC_Normal; }
  OFBool eos() override { return pos_ >= size_; }
  offile_off_t avail() override { return size_ - pos_; }
  offile_off_t read(void* buf, offile_off_t n) override {
    n = std::max<offile_off_t>(0, std::min(n, size_ - pos_));
    if (n > 0) std::memcpy(buf, data_ + pos_, std::size_t(n));
    pos_ += n;
    return n;
  }
  offile_off_t skip(offile_off_t n) override {
    n = std::max<offile_off_t>(0, std::min(n, size_ - pos_));
    pos_ += n;
    return n;
  }
  void putback(offile_off_t n) override { pos_ -= std::max<offile_off_t>(0, std::min(n, pos_)); }

 private:
  const char* data_;
  offile_off_t size_, pos_ = 0;
};

class MemoryStream : public DcmInputStream {
 public:
  // The base only keeps the producer's address.
  MemoryStream(const char* data, offile_off_t size) : DcmInputStream(&producer_), producer_(data, size), data_(data), size_(size) {}
  DcmInputStreamFactory* newFactory() const override;

 private:
  MemoryProducer producer_;
  const char* data_;
  offile_off_t size_;
};

// A stream over the same bytes from the offset of a value (what DCMTK's file stream factory does
// for a file).
class MemoryStreamFactory : public DcmInputStreamFactory {
 public:
  MemoryStreamFactory(const char* data, offile_off_t size, offile_off_t offset) : data_(data), size_(size), offset_(offset) {}
  DcmInputStream* create() const override {
    MemoryStream* s = new MemoryStream(data_, size_);
    s->skip(offset_);
    return s;
  }
  DcmInputStreamFactory* clone() const override { return new MemoryStreamFactory(*this); }
  DcmInputStreamFactoryType ident() const override { return DFT_DcmInputFileStreamFactory; }

 private:
  const char* data_;
  offile_off_t size_, offset_;
};

DcmInputStreamFactory* MemoryStream::newFactory() const {
  // Not through a compression filter: offsets count the bytes as stored.
  if (currentProducer() != &producer_) return nullptr;
  return new MemoryStreamFactory(data_, size_, tell());
}

std::uint32_t le16(const char* p) { return std::uint32_t(std::uint8_t(p[0])) | std::uint32_t(std::uint8_t(p[1])) << 8; }
std::uint32_t le32(const char* p) { return le16(p) | le16(p + 2) << 16; }

// Where the data set starts when the file meta information (group 0002, explicit VR little
// endian, after "DICM") says that it is deflated; npos otherwise.
std::size_t deflated_data_set(const std::string& b) {
  std::size_t pos = 0;
  if (b.size() >= 132 && b.compare(128, 4, "DICM") == 0) pos = 132;
  else if (b.size() >= 4 && b.compare(0, 4, "DICM") == 0) pos = 4;
  else return std::string::npos;
  std::string syntax;
  while (pos + 8 <= b.size() && le16(b.data() + pos) == 0x0002) {
    const std::string vr = b.substr(pos + 4, 2);
    const bool long_length = vr == "OB" || vr == "OD" || vr == "OF" || vr == "OL" || vr == "OV" || vr == "OW" ||
                             vr == "SQ" || vr == "SV" || vr == "UC" || vr == "UN" || vr == "UR" || vr == "UT" || vr == "UV";
    const std::size_t head = long_length ? 12 : 8;
    if (pos + head > b.size()) return std::string::npos;
    const std::size_t length = long_length ? le32(b.data() + pos + 8) : le16(b.data() + pos + 6);
    if (length > b.size() - pos - head) return std::string::npos;
    if (le16(b.data() + pos + 2) == 0x0010) syntax = trimmed(b.substr(pos + head, length));
    pos += head + length;
  }
  return syntax == UID_DeflatedExplicitVRLittleEndianTransferSyntax ? pos : std::string::npos;
}

// The raw deflate stream (DICOM's deflated transfer syntax) inflated, up to 1 GiB.
std::string inflate_data_set(const std::string& b, std::size_t from, const std::string& name) {
  constexpr std::size_t kLimit = std::size_t(1) << 30;
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw std::runtime_error(name + ": zlib cannot be initialised");
  std::string out;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(b.data() + from));
  z.avail_in = uInt(std::min<std::size_t>(b.size() - from, std::numeric_limits<uInt>::max()));
  int r = Z_OK;
  while (r == Z_OK) {
    if (out.size() >= kLimit) {
      inflateEnd(&z);
      throw InputError(name, "", "the deflated data set inflates to more than 1 GiB");
    }
    const std::size_t at = out.size();
    out.resize(at + std::min<std::size_t>(std::max<std::size_t>(at, 1 << 16), kLimit - at));
    z.next_out = reinterpret_cast<Bytef*>(&out[at]);
    z.avail_out = uInt(out.size() - at);
    r = inflate(&z, Z_NO_FLUSH);
    out.resize(out.size() - z.avail_out);
  }
  inflateEnd(&z);
  if (r != Z_STREAM_END)
    throw InputError(name, "", std::string("not a readable DICOM file: its deflated data set is broken (zlib: ") +
                                   (z.msg ? z.msg : "the data ends early") + ")");
  return out;
}

// The parsed file: DCMTK's objects stay alive while items point into them; the bytes (and an
// inflated data set) stay alive while values not yet loaded may be read from them.
struct Dicom {
  DcmFileFormat file;
  std::string inflated;
  DcmDataset* data = nullptr;
};

// Parses the bytes (a DICOM file with or without its preamble and meta header) and checks that
// they hold an RT Structure Set. `bytes` must outlive d.
void load(Dicom& d, const std::string& bytes, const std::string& name) {
  if (!dcmDataDict.isDictionaryLoaded())
    throw std::runtime_error(name + ": DCMTK's data dictionary is not loaded (is its dicom.dic installed? "
                                    "DCMDICTPATH names it)");
  if (bytes.empty()) throw InputError(name, "", "not a DICOM file: it is empty");
  OFCondition c = EC_Normal;
  const std::size_t deflated = deflated_data_set(bytes);
  if (deflated != std::string::npos) {
    // The meta information is not needed: the data set alone, inflated.
    d.inflated = inflate_data_set(bytes, deflated, name);
    MemoryStream in(d.inflated.data(), offile_off_t(d.inflated.size()));
    DcmDataset* data = d.file.getDataset();
    data->transferInit();
    c = data->read(in, EXS_LittleEndianExplicit, EGL_noChange, DCM_MaxReadLength);
    data->transferEnd();
  } else {
    MemoryStream in(bytes.data(), offile_off_t(bytes.size()));
    d.file.transferInit();
    c = d.file.read(in, EXS_Unknown, EGL_noChange, DCM_MaxReadLength);
    d.file.transferEnd();
  }
  if (c.bad()) throw InputError(name, "", std::string("not a readable DICOM file: ") + c.text());
  d.data = d.file.getDataset();
  if (!d.data) throw InputError(name, "", "not a readable DICOM file: it holds no data set");

  std::string sop, modality;
  const bool has_sop = get_string(d.data, DCM_SOPClassUID, sop);
  const bool has_modality = get_string(d.data, DCM_Modality, modality);
  if (!has_sop && !has_modality)
    throw InputError(name, "", "not an RT Structure Set: the file has neither a SOP Class UID nor a Modality");
  if (has_sop && sop != UID_RTStructureSetStorage) {
    const char* known = dcmFindNameOfUID(sop.c_str(), nullptr);
    throw InputError(name, "", "not an RT Structure Set: its SOP Class UID is " + sop +
                                   (known ? std::string(" (") + known + ")" : std::string()) + ", not " +
                                   UID_RTStructureSetStorage + " (RT Structure Set Storage)");
  }
  if (has_modality && modality != "RTSTRUCT")
    throw InputError(name, "", "not an RT Structure Set: its Modality is '" + modality + "', not 'RTSTRUCT'");
}

// The items of a sequence of `item` (none when it is absent); a non-sequence element of that
// tag is an error.
std::vector<DcmItem*> items(DcmItem* item, const DcmTagKey& tag, const std::string& name, const std::string& where,
                            const char* what) {
  std::vector<DcmItem*> out;
  DcmElement* el = nullptr;
  if (item->findAndGetElement(tag, el).bad() || !el) return out;
  if (el->ident() != EVR_SQ)
    throw InputError(name, where, std::string("the ") + what + " is not a sequence (its VR is " +
                                      DcmVR(el->ident()).getVRName() + ")");
  DcmSequenceOfItems* seq = static_cast<DcmSequenceOfItems*>(el);
  for (unsigned long i = 0; i < seq->card(); ++i)
    if (DcmItem* it = seq->getItem(i)) out.push_back(it);
  return out;
}

struct Roi {
  RtstructRoi info;
  std::vector<DcmItem*> contours;   // the items of its Contour Sequences, in order
};

std::string roi_where(const RtstructRoi& r) {
  return r.name.empty() ? "ROI number " + std::to_string(r.number)
                        : "ROI '" + r.name + "' (number " + std::to_string(r.number) + ")";
}

// The ROIs: those of the Structure Set ROI Sequence in its order, then those that only the ROI
// Contour Sequence names; each with its contour items.
std::vector<Roi> collect_rois(DcmDataset* data, const std::string& name) {
  std::vector<Roi> rois;
  std::map<long, std::size_t> by_number;
  const std::vector<DcmItem*> defs = items(data, DCM_StructureSetROISequence, name, "", "Structure Set ROI Sequence");
  for (std::size_t k = 0; k < defs.size(); ++k) {
    const std::string where = "Structure Set ROI Sequence, item " + std::to_string(k);
    std::string number;
    Roi r;
    if (!get_string(defs[k], DCM_ROINumber, number)) throw InputError(name, where, "it has no ROI Number");
    if (!parse_long(first_value(number), r.info.number))
      throw InputError(name, where, "its ROI Number '" + number + "' is not an integer");
    std::string roi_name;
    if (get_string(defs[k], DCM_ROIName, roi_name)) r.info.name = roi_name;
    const auto [it, fresh] = by_number.emplace(r.info.number, rois.size());
    if (!fresh)
      throw InputError(name, where, "ROI number " + std::to_string(r.info.number) + " is given twice (" +
                                        roi_where(rois[it->second].info) + " and " + roi_where(r.info) + ")");
    rois.push_back(std::move(r));
  }
  const std::vector<DcmItem*> sets = items(data, DCM_ROIContourSequence, name, "", "ROI Contour Sequence");
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string where = "ROI Contour Sequence, item " + std::to_string(k);
    std::string ref;
    long number = 0;
    if (!get_string(sets[k], DCM_ReferencedROINumber, ref)) throw InputError(name, where, "it has no Referenced ROI Number");
    if (!parse_long(first_value(ref), number))
      throw InputError(name, where, "its Referenced ROI Number '" + ref + "' is not an integer");
    auto it = by_number.find(number);
    if (it == by_number.end()) {
      Roi r;
      r.info.number = number;
      it = by_number.emplace(number, rois.size()).first;
      rois.push_back(std::move(r));
    }
    Roi& r = rois[it->second];
    const std::vector<DcmItem*> cs = items(sets[k], DCM_ContourSequence, name, roi_where(r.info), "Contour Sequence");
    r.contours.insert(r.contours.end(), cs.begin(), cs.end());
    r.info.contours = r.contours.size();
  }
  return rois;
}

std::string roi_list(const std::vector<Roi>& rois) {
  std::string s;
  for (std::size_t i = 0; i < rois.size(); ++i) {
    const RtstructRoi& r = rois[i].info;
    s += (i ? ", " : "") + std::to_string(r.number) + " '" + r.name + "' (" + std::to_string(r.contours) +
         (r.contours == 1 ? " contour)" : " contours)");
  }
  return s;
}

// The ROI that `roi` (not blank) names: its ROI Name, else its ROI Number.
const Roi& select_roi(const std::vector<Roi>& rois, const std::string& roi, const std::string& name) {
  if (rois.empty()) throw InputError(name, "", "the RT Structure Set holds no ROI");
  const std::string want = trimmed(roi);
  const Roi* found = nullptr;
  for (const Roi& r : rois)
    if (r.info.name == want) {
      if (found)
        throw InputError(name, "", "two ROIs are named '" + want + "' (numbers " + std::to_string(found->info.number) +
                                       " and " + std::to_string(r.info.number) + "): pick one by number");
      found = &r;
    }
  long number = 0;
  if (!found && parse_long(want, number))
    for (const Roi& r : rois)
      if (r.info.number == number) found = &r;
  if (!found)
    throw InputError(name, "", "no ROI named or numbered '" + want + "'; the file's ROIs (number 'name'): " +
                                   roi_list(rois));
  return *found;
}

void check_magnitude(double x, std::size_t index, const std::string& name, const std::string& where) {
  if (std::abs(x) > max_coordinate)
    throw InputError(name, where, "Contour Data value " + std::to_string(index) + " (" + num(x) +
                                      ") exceeds the supported magnitude of 1e15 (rescale the input)");
}

// The numbers of a Contour Data element: decimal strings (DS) as written, or binary floats.
std::vector<double> contour_numbers(DcmItem* item, const std::string& name, const std::string& where) {
  DcmElement* el = nullptr;
  if (item->findAndGetElement(DCM_ContourData, el).bad() || !el) throw InputError(name, where, "it has no Contour Data");
  std::vector<double> out;
  const DcmEVR vr = el->ident();
  if (vr == EVR_DS || vr == EVR_IS || vr == EVR_UN) {
    // UN: explicit-VR writers store a Contour Data longer than 64 KiB (DS's 16-bit length) as
    // UN; its bytes are the decimal strings all the same.
    std::string text;
    bool ok = false;
    if (vr == EVR_UN) {
      Uint8* b = nullptr;
      ok = el->getUint8Array(b).good() || el->getLength() == 0;
      if (ok && b) text.assign(reinterpret_cast<const char*>(b), el->getLength());
    } else {
      char* v = nullptr;
      Uint32 n = 0;
      ok = el->getString(v, n).good();
      text = str(v, n);
    }
    if (!ok)
      throw InputError(name, where, std::string("its Contour Data cannot be read as decimal strings (VR ") +
                                        DcmVR(vr).getVRName() + ")");
    std::size_t start = 0;
    for (std::size_t index = 0;; ++index) {
      const std::size_t end = std::min(text.find('\\', start), text.size());
      const std::string tok = trimmed(text.substr(start, end - start));
      if (!(tok.empty() && end == text.size() && index == 0)) {
        const char* b = tok.data();
        const char* e = b + tok.size();
        if (b != e && *b == '+') ++b;
        double x = 0;
        const auto r = std::from_chars(b, e, x);
        if (r.ptr != e || b == e || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
          throw InputError(name, where, "Contour Data value " + std::to_string(index) + " is not a number ('" + tok + "')");
        if (r.ec == std::errc::result_out_of_range || !std::isfinite(x))
          throw InputError(name, where, "Contour Data value " + std::to_string(index) + " is not a finite number ('" +
                                            tok + "')");
        check_magnitude(x, index, name, where);
        out.push_back(x);
      }
      if (end == text.size()) break;
      start = end + 1;
    }
    return out;
  }
  if (vr == EVR_FD || vr == EVR_FL || vr == EVR_OD || vr == EVR_OF) {
    const unsigned long n = el->getVM();
    for (unsigned long i = 0; i < n; ++i) {
      double x = 0;
      if (vr == EVR_FD || vr == EVR_OD) {
        Float64 f = 0;
        if (el->getFloat64(f, i).bad()) break;
        x = f;
      } else {
        Float32 f = 0;
        if (el->getFloat32(f, i).bad()) break;
        x = f;
      }
      if (!std::isfinite(x))
        throw InputError(name, where, "Contour Data value " + std::to_string(i) + " is not a finite number (" + num(x) + ")");
      check_magnitude(x, i, name, where);
      out.push_back(x);
    }
    return out;
  }
  throw InputError(name, where, std::string("its Contour Data has VR ") + DcmVR(vr).getVRName() +
                                    ", not DS (decimal strings)");
}

// One closed planar contour as read, with its fitted plane.
struct Contour {
  Points<3> P;
  Vec<3> centroid, normal;   // the plane through the centroid
  std::size_t index = 0;     // K, counting the ROI's contours from 0
  std::size_t roi = 0;       // which of the ROIs read
};

// Fits the contour's plane: Newell's normal, or least squares when the polygon's area vector
// cancels (a figure eight); refuses points on a line and contours that are not flat.
void fit_plane(Contour& c, double tol, const std::string& of, const std::string& name, const std::string& where) {
  const Points<3>& P = c.P;
  const Eigen::Index n = P.rows();
  c.centroid = P.colwise().mean().transpose();
  // About the centroid and scaled to a unit size, so that neither tiny nor huge coordinates
  // underflow or overflow in the products below.
  const Points<3> Q = P.rowwise() - c.centroid.transpose();
  const double scale = Q.cwiseAbs().maxCoeff();
  if (!(scale > 0)) throw InputError(name, where, "its " + std::to_string(n) + " points are one point: they bound no area");
  const Points<3> U = Q / scale;
  Vec<3> newell = Vec<3>::Zero();
  double total = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec<3> a = U.row(i).transpose(), b = U.row((i + 1) % n).transpose();
    const Vec<3> x = a.cross(b);
    newell += x;
    total += x.norm();
  }
  if (newell.norm() > 1e-8 * total) {
    c.normal = newell.normalized();
  } else {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec<3> d = U.row(i).transpose();
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / double(n));
    // Eigenvalues increasing: the smallest's vector is the plane's normal; the middle one is the
    // spread across the main direction (zero for points on a line).
    if (eig.info() != Eigen::Success || !(scale * std::sqrt(std::max(0.0, eig.eigenvalues()[1])) > tol))
      throw InputError(name, where, "its " + std::to_string(n) + " points lie on one line: they bound no area");
    c.normal = eig.eigenvectors().col(0).normalized();
  }
  double off = 0;
  for (Eigen::Index i = 0; i < n; ++i) off = std::max(off, std::abs(c.normal.dot(P.row(i).transpose() - c.centroid)));
  if (off > tol)
    throw InputError(name, where, "not planar: its points are up to " + num(off) + " from their plane (tolerance " +
                                      num(tol) + ", " + of + ")");
}

// The ROI's contours, checked (their planes are fitted later, once the box of every ROI read is
// known), appended to `out` with `r` as their ROI; `box` grows by their points.
void read_contours(const Roi& roi, std::size_t r, const std::string& name, Box<3>& box, std::vector<Contour>& out,
                   const WarningCallback& warn) {
  const std::string rw = roi_where(roi.info);
  if (roi.contours.empty()) throw InputError(name, rw, "the ROI has no contours");
  for (std::size_t k = 0; k < roi.contours.size(); ++k) {
    DcmItem* item = roi.contours[k];
    const std::string where = rw + ", contour " + std::to_string(k);
    std::string type;
    if (!get_string(item, DCM_ContourGeometricType, type) || type.empty())
      throw InputError(name, where, "it has no Contour Geometric Type (CLOSED_PLANAR expected)");
    if (type == "OPEN_PLANAR" || type == "OPEN_NONPLANAR" || type == "POINT")
      throw InputError(name, where, "not closed: its Contour Geometric Type is " + type +
                                        "; only closed contours (CLOSED_PLANAR) bound a region");
    if (type != "CLOSED_PLANAR" && type != "CLOSEDPLANAR_XOR")
      throw InputError(name, where, "unknown Contour Geometric Type '" + type + "' (CLOSED_PLANAR expected)");
    const std::vector<double> v = contour_numbers(item, name, where);
    if (v.size() % 3 != 0)
      throw InputError(name, where, "its Contour Data holds " + std::to_string(v.size()) +
                                        " numbers, not a multiple of 3 (x, y, z of each point)");
    Eigen::Index n = Eigen::Index(v.size() / 3);
    std::string count;
    long declared = 0;
    if (get_string(item, DCM_NumberOfContourPoints, count) && !count.empty() &&
        (!parse_long(first_value(count), declared) || declared != long(n)))
      warn(name + ": " + where + ": Number of Contour Points is '" + count + "' but its Contour Data holds " +
           std::to_string(n) + " points; the points are read");
    // A closed contour written with its first point repeated at the end: that point once.
    if (n > 1 && v[0] == v[3 * (n - 1)] && v[1] == v[3 * (n - 1) + 1] && v[2] == v[3 * (n - 1) + 2]) --n;
    if (n < 3)
      throw InputError(name, where, "it has " + std::to_string(n) + (n == 1 ? " point" : " points") +
                                        "; a closed contour needs at least 3");
    Contour c;
    c.index = k;
    c.roi = r;
    c.P.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      c.P.row(i) << v[std::size_t(3 * i)], v[std::size_t(3 * i + 1)], v[std::size_t(3 * i + 2)];
      box.extend(c.P.row(i).transpose());
    }
    out.push_back(std::move(c));
  }
}

// The largest distance of the contour's points from the plane (o, n).
double distance_to(const Contour& c, const Vec<3>& o, const Vec<3>& n) {
  double d = 0;
  for (Eigen::Index i = 0; i < c.P.rows(); ++i) d = std::max(d, std::abs(n.dot(c.P.row(i).transpose() - o)));
  return d;
}

// The sections of the ROIs: coplanar contours of every ROI form one section. `labelled`: each
// contour's label is its ROI's number (else the sections have no labels).
Sections<3> to_sections(const std::vector<const Roi*>& rois, bool labelled, const std::string& name,
                        const WarningCallback& warn) {
  std::vector<Contour> contours;
  Box<3> box;
  for (std::size_t r = 0; r < rois.size(); ++r) read_contours(*rois[r], r, name, box, contours, warn);
  const double diagonal = box.diagonal().norm();
  const double tol = kPlanarTolerance * diagonal;
  const std::string of = rois.size() == 1 ? "1e-4 of the ROI's diagonal" : "1e-4 of the diagonal of the ROIs' points";
  for (Contour& c : contours)
    fit_plane(c, tol, of, name, roi_where(rois[c.roi]->info) + ", contour " + std::to_string(c.index));
  // Groups of coplanar contours, whatever their ROI: a contour joins the group whose first
  // contour's plane holds all of its points within the tolerance (the latest group first: a
  // slice's contours come together).
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t j = 0; j < contours.size(); ++j) {
    const Contour& c = contours[j];
    std::size_t joined = groups.size();
    for (std::size_t g = groups.size(); g-- > 0;) {
      const Contour& first = contours[groups[g].front()];
      if (std::abs(first.normal.dot(c.centroid - first.centroid)) <= tol &&
          distance_to(c, first.centroid, first.normal) <= tol) {
        joined = g;
        break;
      }
    }
    if (joined == groups.size()) groups.emplace_back();
    groups[joined].push_back(j);
  }

  Sections<3> out;
  out.source = name;
  std::vector<double> moved(rois.size(), 0.0);   // per ROI, for its warning
  std::vector<long> projected(rois.size(), 0);
  for (const auto& group : groups) {
    // The section's plane: the contours' normals (made to agree in sign) summed, through the
    // centroid of all of their points.
    const Vec<3> n0 = contours[group.front()].normal;
    Vec<3> n = Vec<3>::Zero(), sum = Vec<3>::Zero();
    Eigen::Index count = 0;
    for (std::size_t j : group) {
      const Contour& c = contours[j];
      n += c.normal.dot(n0) < 0 ? Vec<3>(-c.normal) : c.normal;
      sum += c.centroid * double(c.P.rows());
      count += c.P.rows();
    }
    n.normalize();
    // One sign for parallel planes: the normal's largest component is positive.
    Eigen::Index axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    if (n[axis] < 0) n = -n;
    const Vec<3> o = sum / double(count);
    Section<3> sec;
    sec.origin = o;
    sec.normal = n;
    for (std::size_t j : group) {
      Points<3> P = contours[j].P;
      const std::size_t r = contours[j].roi;
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const double off = n.dot(P.row(i).transpose() - o);
        if (off != 0) {
          moved[r] = std::max(moved[r], std::abs(off));
          ++projected[r];
        }
        P.row(i) -= off * n.transpose();
      }
      sec.contours.push_back(std::move(P));
      if (labelled) sec.labels.push_back(int(rois[r]->info.number));
    }
    out.sections.push_back(std::move(sec));
  }
  for (std::size_t r = 0; r < rois.size(); ++r)
    if (moved[r] > kProjectionWarning * diagonal)
      warn(name + ": " + roi_where(rois[r]->info) + ": " + std::to_string(projected[r]) +
           " points were off their section's plane, by up to " + num(moved[r]) + "; they were projected onto it");
  return out;
}

// Without a chosen ROI, the ROIs that bound a region: those with contours, not all of them
// points or open curves (markers, lines). The others are left out with a warning; with none left
// the file is refused (a single ROI: by what is wrong with its contours).
std::vector<const Roi*> region_rois(const std::vector<Roi>& rois, const std::string& name, const WarningCallback& warn) {
  if (rois.empty()) throw InputError(name, "", "the RT Structure Set holds no ROI");
  if (rois.size() == 1) return {&rois[0]};
  std::vector<const Roi*> out;
  std::string left;
  std::size_t left_out = 0;
  for (const Roi& r : rois) {
    bool region = false;
    for (DcmItem* item : r.contours) {
      std::string type;
      get_string(item, DCM_ContourGeometricType, type);
      region = region || (type != "POINT" && type != "OPEN_PLANAR" && type != "OPEN_NONPLANAR");
    }
    if (region) {
      out.push_back(&r);
      continue;
    }
    left += (left_out++ ? ", " : "") + roi_where(r.info) +
            (r.contours.empty() ? " (no contours)" : " (points or open contours only)");
  }
  if (out.empty())
    throw InputError(name, "", "none of the RT Structure Set's " + std::to_string(rois.size()) +
                                   " ROIs bounds a region: " + left + "; the ROIs (number 'name'): " + roi_list(rois));
  if (left_out)
    warn(name + ": " + std::to_string(left_out) + (left_out == 1 ? " ROI bounds" : " ROIs bound") +
         " no region and " + (left_out == 1 ? "is" : "are") + " left out: " + left);
  // Labels are ROI Numbers, which DICOM makes positive; xsr takes 1 to 65535.
  if (out.size() > 1)
    for (const Roi* r : out)
      if (r->info.number < 1 || r->info.number > kMaxRoiLabel)
        throw InputError(name, roi_where(r->info),
                         "its ROI Number " + std::to_string(r->info.number) + " cannot be its label: reading every ROI, "
                         "each ROI's label is its ROI Number, which must be 1 to " + std::to_string(kMaxRoiLabel) +
                         " (pick one ROI with --roi, the library's and Python's `roi` argument)");
  return out;
}

}  // namespace

Sections<3> parse_rtstruct(const std::string& bytes, const std::string& name, const std::string& roi,
                           const WarningCallback& warn) {
  Dicom d;
  load(d, bytes, name);
  const std::vector<Roi> rois = collect_rois(d.data, name);
  if (!trimmed(roi).empty()) return to_sections({&select_roi(rois, roi, name)}, false, name, warn);
  // Every ROI: each is a label, its ROI Number; one ROI read gives sections without labels.
  const std::vector<const Roi*> read = region_rois(rois, name, warn);
  return to_sections(read, read.size() > 1, name, warn);
}

std::vector<RtstructRoi> parse_rtstruct_rois(const std::string& bytes, const std::string& name) {
  Dicom d;
  load(d, bytes, name);
  std::vector<RtstructRoi> out;
  for (const Roi& r : collect_rois(d.data, name)) out.push_back(r.info);
  return out;
}

Sections<3> read_rtstruct(const std::string& path, const std::string& roi, const WarningCallback& warn) {
  return parse_rtstruct(detail::read_text(path), path, roi, warn);
}

std::vector<RtstructRoi> rtstruct_rois(const std::string& path) {
  return parse_rtstruct_rois(detail::read_text(path), path);
}

}  // namespace xsr
