#include "eeball/ros2/ImageConversion.h"

#include <cmath>
#include <cstring>

namespace eeball::ros2
{
namespace
{
// image_t gains FORMAT_NV12 in one version of messages/image_t.lcm; until then NV12 is converted
template<class T> constexpr bool hasNv12Format = requires { T::FORMAT_NV12; };
template<class T> int8_t nv12Format()
{
  if constexpr(hasNv12Format<T>)
    return T::FORMAT_NV12;
  else
    return T::FORMAT_YUYV;
}
constexpr int8_t formatNv12Source = -1;  // the encoding nv12, before it is mapped

/// bytes per pixel of a packed format's rows (NV12: of its luma rows)
uint32_t rowBytesPerPixel(int8_t format)
{
  switch(format)
  {
    case spl::image_t::FORMAT_YUYV: return 2;
    case spl::image_t::FORMAT_RGB8:
    case spl::image_t::FORMAT_BGR8: return 3;
    default: return 1;  // GRAY8, NV12's luma plane
  }
}

std::optional<int8_t> sourceFormat(const std::string& encoding)
{
  // int8_t{...}: a copy of the value. lcm-gen declares the constants `static const` without a
  // definition, and std::optional's constructor would bind a reference to them (an ODR use: an
  // undefined symbol wherever the optimiser does not fold it, e.g. at -O1).
  if(encoding == "yuv422_yuy2" || encoding == "yuyv")
    return int8_t{spl::image_t::FORMAT_YUYV};
  if(encoding == "rgb8")
    return int8_t{spl::image_t::FORMAT_RGB8};
  if(encoding == "bgr8")
    return int8_t{spl::image_t::FORMAT_BGR8};
  if(encoding == "mono8")
    return int8_t{spl::image_t::FORMAT_GRAY8};
  if(encoding == "nv12")
    return formatNv12Source;
  return std::nullopt;
}

void writeBigEndian32(uint8_t* at, uint32_t v)
{
  at[0] = static_cast<uint8_t>(v >> 24);
  at[1] = static_cast<uint8_t>(v >> 16);
  at[2] = static_cast<uint8_t>(v >> 8);
  at[3] = static_cast<uint8_t>(v);
}

/// NV12 (a luma plane, then interleaved U V at half resolution, both with the same stride) to YUYV
void nv12ToYuyv(const uint8_t* src, uint32_t width, uint32_t height, uint32_t step, uint8_t* dst)
{
  const uint8_t* uvPlane = src + static_cast<std::size_t>(step) * height;
  for(uint32_t y = 0; y < height; ++y)
  {
    const uint8_t* luma = src + static_cast<std::size_t>(y) * step;
    const uint8_t* uv = uvPlane + static_cast<std::size_t>(y / 2) * step;
    uint8_t* row = dst + static_cast<std::size_t>(y) * width * 2;
    for(uint32_t x = 0; x < width; x += 2)
    {
      row[2 * x + 0] = luma[x];
      row[2 * x + 1] = uv[x];
      row[2 * x + 2] = luma[x + 1];
      row[2 * x + 3] = uv[x + 1];
    }
  }
}
}  // namespace

bool imageHasNv12() { return hasNv12Format<spl::image_t>; }

std::optional<int8_t> formatOfEncoding(const std::string& encoding)
{
  const auto f = sourceFormat(encoding);
  if(f && *f == formatNv12Source)
    return nv12Format<spl::image_t>();
  return f;
}

std::optional<Intrinsics> intrinsicsOf(const CameraInfoMsg& info, std::string& error, std::string& warning)
{
  Intrinsics k{info.k[0], info.k[4], info.k[2], info.k[5], info.width, info.height};
  for(double v : info.k)
    if(!std::isfinite(v))
    {
      error = "a camera matrix k with NaN or infinity";
      return std::nullopt;
    }
  if(!(k.fx > 0 && k.fy > 0) || info.width == 0 || info.height == 0)
  {
    error = "no intrinsics (k[0], k[4] must be > 0 and width, height set)";
    return std::nullopt;
  }
  bool zero = true;
  for(double v : info.d)
    zero = zero && v == 0.0;
  const std::string& model = info.distortionModel;
  if(!zero || !(model.empty() || model == "none" || model == "plumb_bob"))
    warning = "distortion model '" + model + "' with " + std::to_string(info.d.size()) +
              (zero ? " zero" : " non-zero") + " coefficients: the images are used as if undistorted";
  return k;
}

const Eigen::Matrix3d& opticalFromCamera()
{
  // columns: the camera frame's x (forward = optical z), y (left = optical -x), z (up = optical -y)
  static const Eigen::Matrix3d m = (Eigen::Matrix3d() << 0, -1, 0,  //
                                    0, 0, -1,                       //
                                    1, 0, 0)
                                     .finished();
  return m;
}

std::string checkImage(const ImageMsg& m, uint32_t maxWidth, uint32_t maxHeight, std::string& detail)
{
  const auto format = sourceFormat(m.encoding);
  if(!format)
  {
    detail = "encoding '" + m.encoding + "' (known: yuv422_yuy2, yuyv, nv12, rgb8, bgr8, mono8)";
    return "unknown_encoding";
  }
  const std::string size = std::to_string(m.width) + "x" + std::to_string(m.height);
  const bool nv12 = *format == formatNv12Source;
  if(m.width == 0 || m.height == 0 || m.width > maxWidth || m.height > maxHeight)
  {
    detail = size + " (at most " + std::to_string(maxWidth) + "x" + std::to_string(maxHeight) + ")";
    return "bad_dimensions";
  }
  if((*format == spl::image_t::FORMAT_YUYV || nv12) && m.width % 2 != 0)
  {
    detail = m.encoding + " with an odd width " + std::to_string(m.width);
    return "bad_dimensions";
  }
  if(nv12 && m.height % 2 != 0)
  {
    detail = "nv12 with an odd height " + std::to_string(m.height);
    return "bad_dimensions";
  }
  const uint64_t minStep = static_cast<uint64_t>(m.width) * rowBytesPerPixel(nv12 ? spl::image_t::FORMAT_GRAY8 : *format);
  const uint64_t rows = nv12 ? m.height + m.height / 2 : m.height;
  if(m.step < minStep || static_cast<uint64_t>(m.step) * rows != m.dataSize)
  {
    detail = m.encoding + " " + size + " with step " + std::to_string(m.step) + " and " +
             std::to_string(m.dataSize) + " data bytes (needs step >= " + std::to_string(minStep) + " and " +
             std::to_string(rows) + " rows of step bytes)";
    return "size_mismatch";
  }
  return {};
}

void encodeImageMessage(const ImageMsg& m, const Intrinsics& k, const Eigen::Isometry3d& groundFromCamera,
                        spl::image_t fields, std::vector<uint8_t>& out)
{
  const bool nv12 = m.encoding == "nv12";
  const bool convert = nv12 && !imageHasNv12();
  fields.width = static_cast<int32_t>(m.width);
  fields.height = static_cast<int32_t>(m.height);
  fields.pixel_format = *formatOfEncoding(m.encoding);
  fields.row_stride = convert ? static_cast<int32_t>(2 * m.width) : static_cast<int32_t>(m.step);
  const std::size_t pixelBytes = convert ? std::size_t(2) * m.width * m.height : m.dataSize;
  const double sx = static_cast<double>(m.width) / k.width, sy = static_cast<double>(m.height) / k.height;
  fields.fx = k.fx * sx;
  fields.fy = k.fy * sy;
  fields.cx = k.cx * sx;
  fields.cy = k.cy * sy;
  const Eigen::Matrix3d& r = groundFromCamera.linear();
  for(int i = 0; i < 3; ++i)
  {
    for(int j = 0; j < 3; ++j)
      fields.rotation[3 * i + j] = r(i, j);
    fields.translation[i] = groundFromCamera.translation()(i);
  }
  // image_t ends in `int32_t size; byte data[size]`: encode the fields with no data, then write
  // the size and put the pixels behind them, straight from the DDS sample
  fields.size = 0;
  fields.data.clear();
  const int head = fields.getEncodedSize();
  out.resize(static_cast<std::size_t>(head) + pixelBytes);
  fields.encode(out.data(), 0, head);
  writeBigEndian32(out.data() + head - 4, static_cast<uint32_t>(pixelBytes));
  if(convert)
    nv12ToYuyv(m.data, m.width, m.height, m.step, out.data() + head);
  else
    std::memcpy(out.data() + head, m.data, pixelBytes);
}
}  // namespace eeball::ros2
