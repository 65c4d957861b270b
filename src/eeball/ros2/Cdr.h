#pragma once
// A small, explicit reader and writer of OMG CDR as ROS 2 puts it on the wire: a 4-byte
// encapsulation header (CDR_BE 00 00, CDR_LE 00 01, and the XCDR2 plain forms 00 06 / 00 07),
// then the fields of a final struct in order, each primitive aligned to its size counted from the
// byte after the header (XCDR1; XCDR2 caps the alignment at 4). The reader never trusts a length:
// every read is checked against the buffer, so that a hostile message is rejected, not followed.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace eeball::ros2
{
class CdrReader
{
public:
  /// data: the whole serialized sample, encapsulation header included
  CdrReader(const uint8_t* data, std::size_t size);

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  std::size_t remaining() const { return ok_ ? size_ - pos_ : 0; }

  bool readU8(uint8_t& v) { return readPrimitive(v); }
  bool readBool(bool& v);
  bool readU32(uint32_t& v) { return readPrimitive(v); }
  bool readI32(int32_t& v) { return readPrimitive(v); }
  bool readF64(double& v) { return readPrimitive(v); }
  /// a CDR string: uint32 length including the terminating NUL, the bytes, the NUL
  bool readString(std::string& v, uint32_t maxLength = 4096);
  /// a sequence<octet>: its length and a view of its bytes inside the buffer (no copy)
  bool readOctets(const uint8_t*& bytes, uint32_t& length);
  /// a sequence's element count, checked against the bytes left (each element >= minElementBytes)
  bool readSequenceLength(uint32_t& n, std::size_t minElementBytes);
  bool fail(const std::string& why);

private:
  template<typename T> bool readPrimitive(T& v);
  bool align(std::size_t n);

  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 4;      ///< after the encapsulation header
  bool swap_ = false;        ///< the sample's byte order differs from this machine's
  std::size_t maxAlign_ = 8; ///< 8 in XCDR1, 4 in XCDR2
  bool ok_ = true;
  std::string error_;
};

/// Writes little-endian XCDR1 (encapsulation CDR_LE), as ROS 2 Humble does; tests, fuzz corpora
/// and the bridge's outgoing samples use it.
class CdrWriter
{
public:
  CdrWriter() { buffer_ = {0x00, 0x01, 0x00, 0x00}; }

  void writeU8(uint8_t v) { writePrimitive(v); }
  void writeBool(bool v) { writePrimitive(static_cast<uint8_t>(v ? 1 : 0)); }
  void writeU32(uint32_t v) { writePrimitive(v); }
  void writeI32(int32_t v) { writePrimitive(v); }
  void writeU16(uint16_t v) { writePrimitive(v); }
  void writeI16(int16_t v) { writePrimitive(v); }
  void writeF32(float v) { writePrimitive(v); }
  void writeF64(double v) { writePrimitive(v); }
  void writeI64(int64_t v) { writePrimitive(v); }
  void writeString(std::string_view s);
  void writeOctets(const uint8_t* bytes, std::size_t n);

  const std::vector<uint8_t>& bytes() const { return buffer_; }
  std::vector<uint8_t> take() { return std::move(buffer_); }

private:
  template<typename T> void writePrimitive(T v)
  {
    static_assert(std::endian::native == std::endian::little, "the writer assumes a little-endian host");
    while((buffer_.size() - 4) % sizeof(T) != 0)
      buffer_.push_back(0);
    const std::size_t at = buffer_.size();
    buffer_.resize(at + sizeof(T));
    std::memcpy(buffer_.data() + at, &v, sizeof(T));
  }
  std::vector<uint8_t> buffer_;
};
}  // namespace eeball::ros2
