// Checkpoint files: a small versioned binary container of named sections (docs/checkpoint.md).
//
// A file is a header and a payload:
//   magic "DMBRKCKP" (8 bytes), u32 format_version, u32 byte-order mark 0x01020304, the kind
//   (a string: what wrote it, e.g. "dembreak.breakage_model" or "minidem 0.1.0"), u64 payload
//   length, u32 CRC-32 of the payload (boost::crc_32_type);
//   payload: u32 number of sections, then per section its name (a string) and its bytes (a
//   string).
// A string is a u64 length and its bytes; integers and doubles are their bytes in the machine's
// order (the byte-order mark refuses a file of the other order), so doubles are bit-exact.
// read_file reads and verifies everything (magic, version, kind, length, checksum, sections)
// before it returns: a truncated, corrupted or foreign file is refused with a parse_error naming
// the source and what is wrong, and nothing of it is used. A section's reader (class reader)
// refuses reading past its end the same way.
#pragma once

#include <boost/crc.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "../concepts.hpp"
#include "../errors.hpp"

namespace dembreak::io::checkpoint {

inline constexpr char magic[8] = {'D', 'M', 'B', 'R', 'K', 'C', 'K', 'P'};
inline constexpr std::uint32_t format_version = 2;
inline constexpr std::uint32_t byte_order_mark = 0x01020304;

/// Builds a section's bytes.
class writer {
public:
  template <class T>
  requires std::is_arithmetic_v<T>
  void value(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes_.append(b, sizeof(T));
  }
  void u64(std::uint64_t v) { value(v); }
  void f64(double v) { value(v); }
  void boolean(bool v) { value(std::uint8_t(v ? 1 : 0)); }
  void text(std::string_view s) {
    u64(s.size());
    bytes_.append(s);
  }
  /// A vector of arithmetic values: its length, then its elements.
  template <class T>
  requires std::is_arithmetic_v<T>
  void values(const std::vector<T>& v) {
    u64(v.size());
    if (!v.empty())
      bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  /// A vector of anything: its length, then put(w, element) for each.
  template <class T, class Put> void each(const std::vector<T>& v, const Put& put) {
    u64(v.size());
    for (const auto& x : v)
      put(*this, x);
  }
  [[nodiscard]] const std::string& bytes() const noexcept { return bytes_; }

private:
  std::string bytes_;
};

/// Reads a section's bytes; every read past the end throws parse_error naming the section.
class reader {
public:
  /// Views `bytes`, which must outlive the reader (a temporary string is refused).
  reader(std::string_view bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {}
  reader(std::string&&, std::string) = delete;

  template <class T>
  requires std::is_arithmetic_v<T> T value() {
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  std::uint64_t u64() { return value<std::uint64_t>(); }
  double f64() { return value<double>(); }
  bool boolean() {
    const auto b = value<std::uint8_t>();
    if (b > 1)
      fail("a boolean is " + std::to_string(b));
    return b == 1;
  }
  std::string text() {
    const auto n = length(1);
    return std::string(take(n), n);
  }
  template <class T>
  requires std::is_arithmetic_v<T> std::vector<T> values() {
    const auto n = length(sizeof(T));
    std::vector<T> v(n);
    if (n > 0)
      std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    return v;
  }
  /// A vector written by writer::each: get(r) gives each element.
  template <class T, class Get> std::vector<T> each(const Get& get) {
    const auto n = length(1);
    std::vector<T> v;
    v.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
      v.push_back(get(*this));
    return v;
  }
  /// A count of elements of at least `size` bytes each, checked against what is left.
  std::size_t length(std::size_t size) {
    const auto n = u64();
    if (n > (bytes_.size() - at_) / size)
      fail("a length of " + std::to_string(n) + " exceeds the " +
           std::to_string(bytes_.size() - at_) + " bytes left");
    return std::size_t(n);
  }
  /// Throws unless the whole section was read.
  void finish() const {
    if (at_ != bytes_.size())
      fail(std::to_string(bytes_.size() - at_) + " bytes left over");
  }
  [[noreturn]] void fail(const std::string& what) const { throw parse_error(name_ + ": " + what); }

private:
  const char* take(std::size_t n) {
    if (n > bytes_.size() - at_)
      fail("truncated (" + std::to_string(n) + " bytes wanted, " +
           std::to_string(bytes_.size() - at_) + " left)");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
  std::string name_;
};

/// The sections of a file, by name, in the order written.
class file {
public:
  void add(std::string name, const writer& w) {
    sections_.emplace_back(std::move(name), w.bytes());
  }
  void add_bytes(std::string name, std::string bytes) {
    sections_.emplace_back(std::move(name), std::move(bytes));
  }
  [[nodiscard]] bool has(std::string_view name) const {
    for (const auto& [n, b] : sections_)
      if (n == name)
        return true;
    return false;
  }
  /// The bytes of section `name`; parse_error naming the source if there is none.
  [[nodiscard]] const std::string& bytes(std::string_view name) const {
    for (const auto& [n, b] : sections_)
      if (n == name)
        return b;
    throw parse_error(source_ + ": checkpoint has no section '" + std::string(name) + "'");
  }
  /// A reader of section `name`, whose messages name the source and the section.
  [[nodiscard]] reader section(std::string_view name) const {
    return reader(bytes(name), source_ + ": section '" + std::string(name) + "'");
  }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& sections() const noexcept {
    return sections_;
  }
  void set_source(std::string s) { source_ = std::move(s); }

private:
  std::vector<std::pair<std::string, std::string>> sections_;
  std::string source_ = "checkpoint";
};

/// CRC-32 (the zip/PNG polynomial) of `bytes`.
[[nodiscard]] inline std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

/// Writes `f` as a file of kind `kind`; throws std::runtime_error if the stream fails.
inline void write_file(std::ostream& out, std::string_view kind, const file& f) {
  writer payload;
  payload.value(std::uint32_t(f.sections().size()));
  for (const auto& [name, bytes] : f.sections()) {
    payload.text(name);
    payload.text(bytes);
  }
  writer head;
  head.value(format_version);
  head.value(byte_order_mark);
  head.text(kind);
  head.u64(payload.bytes().size());
  head.value(crc32(payload.bytes()));
  out.write(magic, sizeof magic);
  out.write(head.bytes().data(), std::streamsize(head.bytes().size()));
  out.write(payload.bytes().data(), std::streamsize(payload.bytes().size()));
  if (!out)
    throw std::runtime_error("writing checkpoint '" + std::string(kind) + "' failed");
}

/// Reads and verifies a whole file of kind `kind` from `in` (to its end, or to the end of the
/// payload the header announces); `source` names it in messages.
[[nodiscard]] inline file read_file(std::istream& in, const std::string& source,
                                    std::string_view kind) {
  const auto fail = [&](const std::string& what) -> void {
    throw parse_error(source + ": not a valid checkpoint: " + what);
  };
  char m[sizeof magic];
  if (!in.read(m, sizeof m))
    fail("truncated (shorter than its header)");
  if (std::memcmp(m, magic, sizeof magic) != 0)
    fail("no checkpoint magic (\"DMBRKCKP\") at its start");
  // The fixed part of the header, then the kind and the rest.
  const auto fixed = [&](std::size_t n) {
    std::string b(n, '\0');
    if (!in.read(b.data(), std::streamsize(n)))
      fail("truncated header");
    return b;
  };
  {
    const std::string bytes = fixed(8); // a reader views its bytes: they must outlive it
    reader h(bytes, source + ": header");
    const auto version = h.value<std::uint32_t>();
    const auto mark = h.value<std::uint32_t>();
    if (mark != byte_order_mark)
      fail("written on a machine of another byte order");
    if (version != format_version)
      fail("format version " + std::to_string(version) + ", this program reads version " +
           std::to_string(format_version));
  }
  std::string written;
  {
    const std::string bytes = fixed(8);
    reader h(bytes, source + ": header");
    const auto n = h.u64();
    if (n > 4096)
      fail("a kind of " + std::to_string(n) + " bytes");
    written = fixed(std::size_t(n));
  }
  if (written != kind)
    fail("written by '" + written + "', expected '" + std::string(kind) + "'");
  const std::string header = fixed(12);
  reader h(header, source + ": header");
  const auto length = h.u64();
  const auto crc = h.value<std::uint32_t>();
  std::string payload;
  // Read in pieces: a corrupted length must not allocate it at once.
  constexpr std::size_t piece = std::size_t(1) << 24;
  for (std::uint64_t left = length; left > 0;) {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(left, piece));
    const std::size_t at = payload.size();
    payload.resize(at + n);
    in.read(payload.data() + at, std::streamsize(n));
    if (std::size_t(in.gcount()) != n)
      fail("truncated: " + std::to_string(at + std::size_t(in.gcount())) + " of " +
           std::to_string(length) + " payload bytes");
    left -= n;
  }
  if (crc32(payload) != crc)
    fail("checksum mismatch (the file is corrupted)");
  file f;
  f.set_source(source);
  reader p(payload, source + ": payload");
  const auto count = p.value<std::uint32_t>();
  for (std::uint32_t k = 0; k < count; ++k) {
    auto name = p.text();
    auto bytes = p.text();
    f.add_bytes(std::move(name), std::move(bytes));
  }
  p.finish();
  return f;
}

/// A particle's breakage state (concepts.hpp), field by field.
inline void put(writer& w, const particle_state& s) {
  w.f64(s.fracture_energy);
  w.f64(s.compression_energy);
  w.f64(s.credit);
  w.f64(s.stroke_energy);
  w.f64(s.stroke_peak);
  w.u64(s.uid);
  w.u64(s.events);
  w.u64(s.sibling_group);
  w.value(s.contacts);
  w.value(s.sibling_contacts);
  w.boolean(s.pending);
}
inline particle_state get_particle_state(reader& r) {
  particle_state s;
  s.fracture_energy = r.f64();
  s.compression_energy = r.f64();
  s.credit = r.f64();
  s.stroke_energy = r.f64();
  s.stroke_peak = r.f64();
  s.uid = r.u64();
  s.events = r.u64();
  s.sibling_group = r.u64();
  s.contacts = r.value<std::uint32_t>();
  s.sibling_contacts = r.value<std::uint32_t>();
  s.pending = r.boolean();
  return s;
}

} // namespace dembreak::io::checkpoint
