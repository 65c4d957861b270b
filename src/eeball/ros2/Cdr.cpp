#include "eeball/ros2/Cdr.h"

#include <algorithm>
#include <bit>

namespace eeball::ros2
{
CdrReader::CdrReader(const uint8_t* data, std::size_t size) : data_(data), size_(size)
{
  if(size < 4)
  {
    fail("shorter than the 4-byte encapsulation header");
    return;
  }
  // data[0] is 0 for every encapsulation this reader knows; data[1] names it
  const bool little = (data[1] & 1) != 0;
  if(data[0] != 0 || (data[1] != 0x00 && data[1] != 0x01 && data[1] != 0x06 && data[1] != 0x07))
  {
    fail("unknown encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
         " (only plain CDR / XCDR2 of final types)");
    return;
  }
  maxAlign_ = data[1] >= 0x06 ? 4 : 8;
  swap_ = little != (std::endian::native == std::endian::little);
}

bool CdrReader::fail(const std::string& why)
{
  if(ok_)
  {
    ok_ = false;
    error_ = why;
  }
  return false;
}

bool CdrReader::align(std::size_t n)
{
  n = std::min(n, maxAlign_);
  const std::size_t offset = pos_ - 4;
  const std::size_t pad = (n - offset % n) % n;
  if(pad > size_ - pos_)
    return fail("truncated (padding at byte " + std::to_string(pos_) + ")");
  pos_ += pad;
  return true;
}

template<typename T> bool CdrReader::readPrimitive(T& v)
{
  if(!ok_ || !align(sizeof(T)))
    return false;
  if(sizeof(T) > size_ - pos_)
    return fail("truncated (a " + std::to_string(sizeof(T)) + "-byte field at byte " + std::to_string(pos_) + ")");
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, data_ + pos_, sizeof(T));
  if(swap_)
    std::reverse(raw, raw + sizeof(T));
  std::memcpy(&v, raw, sizeof(T));
  pos_ += sizeof(T);
  return true;
}

template bool CdrReader::readPrimitive<uint8_t>(uint8_t&);
template bool CdrReader::readPrimitive<uint32_t>(uint32_t&);
template bool CdrReader::readPrimitive<int32_t>(int32_t&);
template bool CdrReader::readPrimitive<double>(double&);

bool CdrReader::readBool(bool& v)
{
  uint8_t b = 0;
  if(!readU8(b))
    return false;
  if(b > 1)
    return fail("a boolean of value " + std::to_string(b));
  v = b == 1;
  return true;
}

bool CdrReader::readString(std::string& v, uint32_t maxLength)
{
  uint32_t n = 0;
  if(!readU32(n))
    return false;
  if(n == 0)  // not valid CDR (the NUL is counted), but some writers send it for ""
  {
    v.clear();
    return true;
  }
  if(n > size_ - pos_)
    return fail("a string of " + std::to_string(n) + " bytes with " + std::to_string(size_ - pos_) + " left");
  if(n - 1 > maxLength)
    return fail("a string of " + std::to_string(n - 1) + " characters (at most " + std::to_string(maxLength) + ")");
  if(data_[pos_ + n - 1] != 0)
    return fail("a string without its terminating NUL");
  v.assign(reinterpret_cast<const char*>(data_ + pos_), n - 1);
  if(v.find('\0') != std::string::npos)
    return fail("a string with a NUL inside");
  pos_ += n;
  return true;
}

bool CdrReader::readOctets(const uint8_t*& bytes, uint32_t& length)
{
  if(!readSequenceLength(length, 1))
    return false;
  bytes = data_ + pos_;
  pos_ += length;
  return true;
}

bool CdrReader::readSequenceLength(uint32_t& n, std::size_t minElementBytes)
{
  if(!readU32(n))
    return false;
  if(minElementBytes > 0 && n > (size_ - pos_) / minElementBytes)
    return fail("a sequence of " + std::to_string(n) + " elements with " + std::to_string(size_ - pos_) +
                " bytes left");
  return true;
}

void CdrWriter::writeString(std::string_view s)
{
  writeU32(static_cast<uint32_t>(s.size() + 1));
  buffer_.insert(buffer_.end(), s.begin(), s.end());
  buffer_.push_back(0);
}

void CdrWriter::writeOctets(const uint8_t* bytes, std::size_t n)
{
  writeU32(static_cast<uint32_t>(n));
  buffer_.insert(buffer_.end(), bytes, bytes + n);
}
}  // namespace eeball::ros2
