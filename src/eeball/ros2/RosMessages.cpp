#include "eeball/ros2/RosMessages.h"

#include "eeball/ros2/Cdr.h"

namespace eeball::ros2
{
namespace
{
constexpr uint32_t maxFrameIdLength = 256;

bool readHeader(CdrReader& r, Header& h)
{
  return r.readI32(h.stamp.sec) && r.readU32(h.stamp.nanosec) && r.readString(h.frameId, maxFrameIdLength);
}

void writeHeader(CdrWriter& w, const Header& h)
{
  w.writeI32(h.stamp.sec);
  w.writeU32(h.stamp.nanosec);
  w.writeString(h.frameId);
}

template<std::size_t N> bool readArray(CdrReader& r, std::array<double, N>& a)
{
  for(double& v : a)
    if(!r.readF64(v))
      return false;
  return true;
}

DecodeResult finish(const CdrReader& r, const char* type)
{
  if(!r.ok())
    return {std::string(type) + ": " + r.error()};
  return {};
}
}  // namespace

RosTime RosTime::fromNanos(int64_t ns)
{
  int64_t sec = ns / 1000000000LL, rest = ns % 1000000000LL;
  if(rest < 0)
  {
    rest += 1000000000LL;
    --sec;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(rest)};
}

DecodeResult decodeImage(const uint8_t* cdr, std::size_t size, ImageMsg& out)
{
  CdrReader r(cdr, size);
  readHeader(r, out.header) && r.readU32(out.height) && r.readU32(out.width) && r.readString(out.encoding, 64) &&
    r.readU8(out.isBigendian) && r.readU32(out.step) && r.readOctets(out.data, out.dataSize);
  return finish(r, "sensor_msgs/msg/Image");
}

DecodeResult decodeCameraInfo(const uint8_t* cdr, std::size_t size, CameraInfoMsg& out)
{
  CdrReader r(cdr, size);
  uint32_t nd = 0;
  if(readHeader(r, out.header) && r.readU32(out.height) && r.readU32(out.width) &&
     r.readString(out.distortionModel, 64) && r.readSequenceLength(nd, 8))
  {
    out.d.resize(nd);
    for(double& v : out.d)
      if(!r.readF64(v))
        break;
    readArray(r, out.k) && readArray(r, out.r) && readArray(r, out.p) && r.readU32(out.binningX) &&
      r.readU32(out.binningY) && r.readU32(out.roiX) && r.readU32(out.roiY) && r.readU32(out.roiHeight) &&
      r.readU32(out.roiWidth) && r.readBool(out.roiDoRectify);
  }
  return finish(r, "sensor_msgs/msg/CameraInfo");
}

DecodeResult decodeTfMessage(const uint8_t* cdr, std::size_t size, std::vector<TransformStampedMsg>& out,
                             uint32_t maxTransforms)
{
  CdrReader r(cdr, size);
  out.clear();
  uint32_t n = 0;
  // a transform takes at least 4 + 4 + 4 (empty frame_id) + 4 (empty child) + 7 * 8 bytes
  if(r.readSequenceLength(n, 72))
  {
    if(n > maxTransforms)
      r.fail("a TFMessage of " + std::to_string(n) + " transforms (at most " + std::to_string(maxTransforms) + ")");
    else
    {
      out.resize(n);
      for(TransformStampedMsg& t : out)
      {
        if(!(readHeader(r, t.header) && r.readString(t.childFrameId, maxFrameIdLength)))
          break;
        bool ok = true;
        for(double& v : t.translation)
          ok = ok && r.readF64(v);
        for(double& v : t.rotation)
          ok = ok && r.readF64(v);
        if(!ok)
          break;
      }
    }
  }
  if(!r.ok())
    out.clear();
  return finish(r, "tf2_msgs/msg/TFMessage");
}

std::vector<uint8_t> encodeImage(const ImageMsg& m)
{
  CdrWriter w;
  writeHeader(w, m.header);
  w.writeU32(m.height);
  w.writeU32(m.width);
  w.writeString(m.encoding);
  w.writeU8(m.isBigendian);
  w.writeU32(m.step);
  w.writeOctets(m.data, m.dataSize);
  return w.take();
}

std::vector<uint8_t> encodeCameraInfo(const CameraInfoMsg& m)
{
  CdrWriter w;
  writeHeader(w, m.header);
  w.writeU32(m.height);
  w.writeU32(m.width);
  w.writeString(m.distortionModel);
  w.writeU32(static_cast<uint32_t>(m.d.size()));
  for(double v : m.d)
    w.writeF64(v);
  for(double v : m.k)
    w.writeF64(v);
  for(double v : m.r)
    w.writeF64(v);
  for(double v : m.p)
    w.writeF64(v);
  for(uint32_t v : {m.binningX, m.binningY, m.roiX, m.roiY, m.roiHeight, m.roiWidth})
    w.writeU32(v);
  w.writeBool(m.roiDoRectify);
  return w.take();
}

std::vector<uint8_t> encodeTfMessage(const std::vector<TransformStampedMsg>& transforms)
{
  CdrWriter w;
  w.writeU32(static_cast<uint32_t>(transforms.size()));
  for(const TransformStampedMsg& t : transforms)
  {
    writeHeader(w, t.header);
    w.writeString(t.childFrameId);
    for(double v : t.translation)
      w.writeF64(v);
    for(double v : t.rotation)
      w.writeF64(v);
  }
  return w.take();
}
}  // namespace eeball::ros2
