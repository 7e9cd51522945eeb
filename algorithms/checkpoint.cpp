// GCC 12 reports a false -Wrestrict inside std::string's operator+ at -O3 (GCC bug 105651).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "retractbench/algorithms/checkpoint.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "retractbench/algorithms/adam.h"
#include "retractbench/algorithms/networks.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints assume little-endian");
constexpr char kMagic[8] = {'R', 'B', 'C', 'K', 'P', 'T', 0, 0};
constexpr std::size_t kHeader = 8 + 4 + 8;

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

template <typename T>
void Append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

void CheckNormalizer(const CheckpointReader& r, const Eigen::VectorXd& mean, const Eigen::VectorXd& m2,
                     double steps, const std::string& what) {
  r.RequireFinite(mean.data(), mean.size(), what + " mean");
  r.RequireFinite(m2.data(), m2.size(), what + " M2");
  if ((m2.array() < 0).any()) r.Fail(what + " M2 holds a negative value (expected >= 0)");
  if (!std::isfinite(steps) || steps < 0) r.Fail(what + " step count is not a finite number >= 0");
}

void CheckpointWriter::U64(std::uint64_t v) { Append(payload_, v); }
void CheckpointWriter::F64(double v) { Append(payload_, v); }
void CheckpointWriter::String(const std::string& s) {
  U64(s.size());
  payload_.append(s);
}
void CheckpointWriter::Doubles(const double* data, std::size_t n) {
  U64(n);
  payload_.append(reinterpret_cast<const char*>(data), n * sizeof(double));
}
void CheckpointWriter::Ints(const std::vector<int>& v) {
  U64(v.size());
  for (int x : v) I64(x);
}
void CheckpointWriter::Bytes(const std::vector<std::uint8_t>& v) {
  U64(v.size());
  payload_.append(reinterpret_cast<const char*>(v.data()), v.size());
}

std::string CheckpointWriter::Finish() const {
  std::string out(kMagic, 8);
  Append(out, kCheckpointVersion);
  Append(out, static_cast<std::uint64_t>(payload_.size()));
  out += payload_;
  Append(out, Fnv1a(payload_));
  return out;
}

void CheckpointWriter::WriteTo(const std::filesystem::path& path) const {
  WriteFileAtomic(path, Finish());
}

CheckpointReader CheckpointReader::Open(const std::filesystem::path& path) {
  return CheckpointReader(ReadFile(path), path.string());
}

CheckpointReader::CheckpointReader(std::string bytes, std::string source)
    : source_(std::move(source)) {
  if (bytes.size() < kHeader + 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    Fail("not a retractbench checkpoint (bad magic or too short)");
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + 8, 4);
  if (version != kCheckpointVersion)
    Fail("checkpoint format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kCheckpointVersion));
  std::uint64_t size;
  std::memcpy(&size, bytes.data() + 12, 8);
  if (size != bytes.size() - kHeader - 8)
    Fail("truncated or padded: header says " + std::to_string(size) + " payload bytes, file has " +
         std::to_string(bytes.size() - kHeader - 8));
  payload_ = bytes.substr(kHeader, size);
  std::uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + kHeader + size, 8);
  if (checksum != Fnv1a(payload_)) Fail("corrupt: checksum mismatch");
}

void CheckpointReader::Fail(const std::string& message) const {
  throw Error("checkpoint " + source_ + ": " + message);
}

void CheckpointReader::Read(void* out, std::size_t n) {
  if (pos_ + n > payload_.size()) Fail("ends early (inconsistent content)");
  if (n == 0) return;  // an empty vector's data() may be null, and memcpy must not see it
  std::memcpy(out, payload_.data() + pos_, n);
  pos_ += n;
}

void CheckpointReader::ExpectTag(const std::string& tag) {
  const std::string found = String();
  if (found != tag) Fail("expected section '" + tag + "', found '" + found + "'");
}

std::uint64_t CheckpointReader::U64() {
  std::uint64_t v;
  Read(&v, 8);
  return v;
}
double CheckpointReader::F64() {
  double v;
  Read(&v, 8);
  return v;
}
std::string CheckpointReader::String() {
  const std::uint64_t n = U64();
  if (n > payload_.size() - pos_) Fail("ends early (string)");
  std::string s = payload_.substr(pos_, n);
  pos_ += n;
  return s;
}
std::vector<double> CheckpointReader::Doubles() {
  const std::uint64_t n = U64();
  if (n > (payload_.size() - pos_) / sizeof(double)) Fail("ends early (array)");
  std::vector<double> v(n);
  Read(v.data(), n * sizeof(double));
  return v;
}
void CheckpointReader::Vector(Eigen::VectorXd& v, Eigen::Index expected, const std::string& what) {
  const std::vector<double> d = Doubles();
  if (static_cast<Eigen::Index>(d.size()) != expected)
    Fail(what + " has " + std::to_string(d.size()) + " values, this configuration expects " +
         std::to_string(expected) + " (was it written with other hyperparameters or task?)");
  v = Eigen::Map<const Eigen::VectorXd>(d.data(), expected);
}
std::vector<int> CheckpointReader::Ints() {
  const std::uint64_t n = U64();
  if (n > (payload_.size() - pos_) / 8) Fail("ends early (int array)");
  std::vector<int> v(n);
  for (auto& x : v) x = static_cast<int>(I64());
  return v;
}
std::int64_t CheckpointReader::I64In(std::int64_t lo, std::int64_t hi, const std::string& what) {
  const std::int64_t v = I64();
  if (v < lo || v > hi) {
    Fail(what + " is " + std::to_string(v) + ", expected " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return v;
}

void CheckpointReader::RequireFinite(const double* data, std::size_t n, const std::string& what) const {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) Fail(what + " holds a non-finite value (NaN or inf) at index " + std::to_string(i));
  }
}

std::vector<std::uint8_t> CheckpointReader::Bytes() {
  const std::uint64_t n = U64();
  if (n > payload_.size() - pos_) Fail("ends early (bytes)");
  std::vector<std::uint8_t> v(n);
  Read(v.data(), n);
  return v;
}

void WriteMlp(CheckpointWriter& w, const Mlp& net) {
  w.Tag("mlp");
  w.U64(net.layers().size());
  for (const LayerSpec& l : net.layers()) {
    w.Ints({l.in, l.out, static_cast<int>(l.activation), l.bias ? 1 : 0});
  }
  w.Vector(net.params());
}

Mlp ReadMlp(CheckpointReader& r) {
  r.ExpectTag("mlp");
  const std::uint64_t n = r.U64();
  if (n == 0 || n > 1000) r.Fail("network has an implausible number of layers");
  std::vector<LayerSpec> layers;
  double weights = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::vector<int> v = r.Ints();
    if (v.size() != 4 || v[0] < 1 || v[1] < 1 || v[2] < 0 || v[2] > 4 || v[3] < 0 || v[3] > 1)
      r.Fail("bad layer record (layer " + std::to_string(k) + ")");
    if (k > 0 && v[0] != layers.back().out)
      r.Fail("layer " + std::to_string(k) + " takes " + std::to_string(v[0]) + " inputs, the previous gives " +
             std::to_string(layers.back().out) + " (layer sizes do not chain)");
    // Bounded before allocating: the parameters must be in the file.
    weights += (static_cast<double>(v[0]) + 1) * v[1];
    if (weights > 1e9) r.Fail("network is implausibly large (more than 1e9 parameters)");
    LayerSpec l;
    l.in = v[0];
    l.out = v[1];
    l.activation = static_cast<Activation>(v[2]);
    l.bias = v[3] != 0;
    layers.push_back(l);
  }
  Mlp net(layers);
  r.Vector(net.params(), net.num_params(), "network parameters");
  r.RequireFinite(net.params().data(), net.params().size(), "network parameters");
  return net;
}

void ReadMlpInto(CheckpointReader& r, Mlp& net, const std::string& what) {
  Mlp stored = ReadMlp(r);
  const auto& a = stored.layers();
  const auto& b = net.layers();
  bool same = a.size() == b.size();
  for (size_t k = 0; same && k < a.size(); ++k)
    same = a[k].in == b[k].in && a[k].out == b[k].out && a[k].activation == b[k].activation &&
           a[k].bias == b[k].bias;
  if (!same) {
    auto describe = [](const std::vector<LayerSpec>& ls) {
      std::string s = std::to_string(ls.front().in);
      for (const auto& l : ls) s += "-" + std::to_string(l.out) + "(" + ActivationName(l.activation) + ")";
      return s;
    };
    r.Fail(what + " is " + describe(a) + " in the checkpoint but " + describe(b) +
           " in this configuration");
  }
  net.params() = stored.params();
}

void WriteAdam(CheckpointWriter& w, Adam& adam) {
  w.Tag("adam");
  w.Vector(adam.m());
  w.Vector(adam.v());
  w.I64(adam.t());
}

void ReadAdamInto(CheckpointReader& r, Adam& adam, Eigen::Index size, const std::string& what) {
  r.ExpectTag("adam");
  r.Vector(adam.m(), size, what + " Adam m");
  r.Vector(adam.v(), size, what + " Adam v");
  r.RequireFinite(adam.m().data(), adam.m().size(), what + " Adam m");
  r.RequireFinite(adam.v().data(), adam.v().size(), what + " Adam v");
  if ((adam.v().array() < 0).any()) r.Fail(what + " Adam v holds a negative value (expected >= 0)");
  adam.t() = r.I64In(0, 1'000'000'000'000, what + " Adam t");
}

void WriteNormalizer(CheckpointWriter& w, Normalizer& n) {
  w.Tag("normalizer");
  w.Vector(n.mean());
  w.Vector(n.m2());
  w.F64(n.steps_ref());
}

void ReadNormalizerInto(CheckpointReader& r, Normalizer& n, const std::string& what) {
  r.ExpectTag("normalizer");
  const Eigen::Index size = n.size();
  r.Vector(n.mean(), size, what + " mean");
  r.Vector(n.m2(), size, what + " M2");
  n.steps_ref() = r.F64();
  CheckNormalizer(r, n.mean(), n.m2(), n.steps_ref(), what);
}

}  // namespace rb
