#pragma once
// Versioned binary checkpoints. Layout:
//   "RBCKPT\0\0" (8 bytes) | format version (u32) | payload size (u64) | payload |
//   FNV-1a 64 checksum of the payload (u64)
// The payload is a sequence of tagged sections of little-endian values; readers check every
// tag and size, so a checkpoint from another configuration is refused with a message that
// says what differs, and a damaged one is refused by the checksum. Values are stored bit-exact,
// so a resumed run continues with exactly the state it saved.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rb {

class Mlp;
class Adam;
class Normalizer;

inline constexpr std::uint32_t kCheckpointVersion = 1;

class CheckpointWriter {
 public:
  void Tag(const std::string& tag) { String(tag); }
  void U64(std::uint64_t v);
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v);
  void Bool(bool v) { U64(v ? 1 : 0); }
  void String(const std::string& s);
  void Doubles(const double* data, std::size_t n);
  void Vector(const Eigen::VectorXd& v) { Doubles(v.data(), static_cast<std::size_t>(v.size())); }
  void Doubles(const std::vector<double>& v) { Doubles(v.data(), v.size()); }
  void Ints(const std::vector<int>& v);
  void Bytes(const std::vector<std::uint8_t>& v);
  // Header + payload + checksum.
  std::string Finish() const;
  // Finish() and write atomically.
  void WriteTo(const std::filesystem::path& path) const;

 private:
  std::string payload_;
};

class CheckpointReader {
 public:
  // Checks magic, version, size and checksum; throws rb::Error naming the file otherwise.
  static CheckpointReader Open(const std::filesystem::path& path);
  CheckpointReader(std::string bytes, std::string source);

  void ExpectTag(const std::string& tag);
  std::uint64_t U64();
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64();
  bool Bool() { return U64() != 0; }
  std::string String();
  std::vector<double> Doubles();
  // Reads a vector that must have `expected` elements; `what` names it in the error.
  void Vector(Eigen::VectorXd& v, Eigen::Index expected, const std::string& what);
  std::vector<int> Ints();
  std::vector<std::uint8_t> Bytes();
  // A crafted or damaged file can carry a valid checksum: every value that matters is checked
  // too. An integer in [lo, hi], and values that must all be finite (`what` names them).
  std::int64_t I64In(std::int64_t lo, std::int64_t hi, const std::string& what);
  void RequireFinite(const double* data, std::size_t n, const std::string& what) const;
  [[noreturn]] void Fail(const std::string& message) const;
  // True once every payload byte has been read: a section added at the end of a newer format
  // is optional, so older checkpoints still load.
  bool AtEnd() const { return pos_ == payload_.size(); }
  const std::string& source() const { return source_; }

 private:
  void Read(void* out, std::size_t n);
  std::string payload_;
  std::size_t pos_ = 0;
  std::string source_;
};

// Networks and optimiser state. The Read*Into forms check that the stored structure matches
// the object's (layer sizes, activations), naming `what` in the error.
void WriteMlp(CheckpointWriter& w, const Mlp& net);
Mlp ReadMlp(CheckpointReader& r);
void ReadMlpInto(CheckpointReader& r, Mlp& net, const std::string& what);
void WriteAdam(CheckpointWriter& w, Adam& adam);
void ReadAdamInto(CheckpointReader& r, Adam& adam, Eigen::Index size, const std::string& what);
void WriteNormalizer(CheckpointWriter& w, Normalizer& n);
void ReadNormalizerInto(CheckpointReader& r, Normalizer& n, const std::string& what);
// Fails unless mean and M2 are finite, M2 >= 0 and the step count finite and >= 0.
void CheckNormalizer(const CheckpointReader& r, const Eigen::VectorXd& mean, const Eigen::VectorXd& m2,
                     double steps, const std::string& what);

}  // namespace rb
