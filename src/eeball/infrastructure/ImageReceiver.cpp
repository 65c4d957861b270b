#include "eeball/infrastructure/ImageReceiver.h"

#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "eeball/image/Nv12Conversion.h"
#include "eeball/image/YuyvConversion.h"

namespace
{
/// Bytes of an encoded image_t with no pixel data: fingerprint + every field up to 'size'.
std::size_t headerBytes()
{
  static const std::size_t n = [] {
    spl::image_t empty{};
    empty.size = 0;
    return static_cast<std::size_t>(empty.getEncodedSize());
  }();
  return n;
}

int bytesPerPixel(int8_t format)
{
  switch(format)
  {
    case spl::image_t::FORMAT_YUYV: return 2;
    case spl::image_t::FORMAT_RGB8:
    case spl::image_t::FORMAT_BGR8: return 3;
    case spl::image_t::FORMAT_GRAY8: return 1;
    default: return 0;
  }
}

bool allFinite(const double* v, int n)
{
  for(int i = 0; i < n; ++i)
    if(!std::isfinite(v[i]))
      return false;
  return true;
}
} // namespace

RejectReason ImageReceiver::decode(const uint8_t* data, std::size_t size, spl::image_t& msg, const uint8_t*& pixels,
                                   std::string& detail)
{
  pixels = nullptr;
  const std::size_t header = headerBytes();
  if(!data || size < header)
  {
    detail = "message of " + std::to_string(size) + " bytes is shorter than an image_t header (" +
             std::to_string(header) + ")";
    return RejectReason::decodeFailed;
  }
  int64_t hash = 0;
  for(int i = 0; i < 8; ++i)
    hash = static_cast<int64_t>((static_cast<uint64_t>(hash) << 8) | data[i]);
  if(hash != spl::image_t::getHash())
  {
    detail = "fingerprint does not match spl.image_t (another message type on an image channel?)";
    return RejectReason::decodeFailed;
  }
  // 'size' is the last fixed field (big-endian int32), directly before the pixel bytes.
  const uint8_t* s = data + header - 4;
  const int32_t declared = static_cast<int32_t>((uint32_t(s[0]) << 24) | (uint32_t(s[1]) << 16) |
                                                (uint32_t(s[2]) << 8) | uint32_t(s[3]));
  if(declared < 0 || static_cast<std::size_t>(declared) != size - header)
  {
    detail = "declared data size " + std::to_string(declared) + " but " + std::to_string(size - header) +
             " bytes follow the header (truncated or padded message)";
    return RejectReason::decodeFailed;
  }
  // LCM's decoder would copy the pixels into msg.data: decode a copy of the header that declares no
  // pixels instead, and hand the pixels on where they are (the bytes stay valid for the frame).
  thread_local std::vector<uint8_t> head;
  head.assign(data, data + header);
  std::memset(head.data() + header - 4, 0, 4);
  if(msg.decode(head.data(), 0, static_cast<int>(header)) != static_cast<int>(header))
  {
    detail = "LCM decoding failed";
    return RejectReason::decodeFailed;
  }
  msg.size = declared;
  pixels = data + header;
  return RejectReason::none;
}

RejectReason ImageReceiver::validate(const spl::image_t& m, std::string& detail) const
{
  if(requireCameraMatch && m.camera != static_cast<int8_t>(theIncomingImage.channelCamera))
  {
    detail = "camera " + std::to_string(m.camera) + " on the channel of camera " +
             std::to_string(static_cast<int>(theIncomingImage.channelCamera));
    return RejectReason::cameraMismatch;
  }
  if(m.camera != spl::image_t::CAMERA_TOP && m.camera != spl::image_t::CAMERA_BOTTOM)
  {
    detail = "unknown camera " + std::to_string(m.camera);
    return RejectReason::cameraMismatch;
  }
  const int bpp = bytesPerPixel(m.pixel_format);
  const bool nv12 = m.pixel_format == spl::image_t::FORMAT_NV12;
  if(bpp == 0 && m.pixel_format != spl::image_t::FORMAT_MJPEG && !nv12)
  {
    detail = "pixel_format " + std::to_string(m.pixel_format);
    return RejectReason::unknownFormat;
  }
  if(m.width < 2 || m.height < 2 || m.width > maxWidth || m.height > maxHeight || m.width % 2 != 0)
  {
    detail = std::to_string(m.width) + "x" + std::to_string(m.height) + " (need even width, 2.." +
             std::to_string(maxWidth) + " x 2.." + std::to_string(maxHeight) + ")";
    return RejectReason::badDimensions;
  }
  if(nv12)
  {
    // 4:2:0: one chroma pair per 2 x 2 block, so the height must be even too
    if(m.height % 2 != 0)
    {
      detail = "NV12 " + std::to_string(m.width) + "x" + std::to_string(m.height) + " (need even width and height)";
      return RejectReason::badDimensions;
    }
    if(m.row_stride < m.width)
    {
      detail = "row_stride " + std::to_string(m.row_stride) + " < NV12 row of " + std::to_string(m.width) + " bytes";
      return RejectReason::badStride;
    }
    const int64_t expected = int64_t(m.row_stride) * m.height * 3 / 2;  // Y plane, then the UV plane
    if(int64_t(m.size) != expected)
    {
      detail = "size " + std::to_string(m.size) + " != NV12 row_stride " + std::to_string(m.row_stride) +
               " * height " + std::to_string(m.height) + " * 3 / 2";
      return RejectReason::sizeMismatch;
    }
  }
  else if(bpp > 0)
  {
    const int64_t row = int64_t(m.width) * bpp;
    if(m.row_stride < row)
    {
      detail = "row_stride " + std::to_string(m.row_stride) + " < row of " + std::to_string(row) + " bytes";
      return RejectReason::badStride;
    }
    const int64_t expected = int64_t(m.row_stride) * m.height;
    if(int64_t(m.size) != expected)
    {
      detail = "size " + std::to_string(m.size) + " != row_stride " + std::to_string(m.row_stride) +
               " * height " + std::to_string(m.height);
      return RejectReason::sizeMismatch;
    }
  }
  else if(m.size < 4)
  {
    detail = "MJPEG frame with " + std::to_string(m.size) + " bytes";
    return RejectReason::sizeMismatch;
  }
  const double intr[4] = {m.fx, m.fy, m.cx, m.cy};
  if(!allFinite(intr, 4) || m.fx < 1.0 || m.fy < 1.0 || m.fx > 1e5 || m.fy > 1e5 || m.cx < 0 ||
     m.cx > m.width || m.cy < 0 || m.cy > m.height)
  {
    detail = "fx=" + std::to_string(m.fx) + " fy=" + std::to_string(m.fy) + " cx=" + std::to_string(m.cx) +
             " cy=" + std::to_string(m.cy);
    return RejectReason::badIntrinsics;
  }
  if(!checkPose_)
    return RejectReason::none;  // the pose comes from the robot state (CameraMatrixProvider)
  if(!allFinite(m.rotation, 9) || !allFinite(m.translation, 3))
  {
    detail = "pose has NaN or infinite entries";
    return RejectReason::badPose;
  }
  Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.rotation);
  const double orthoError = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if(orthoError > maxRotationError || r.determinant() < 0)
  {
    detail = "rotation is not a rotation matrix (|R^T R - I| = " + std::to_string(orthoError) + ")";
    return RejectReason::badPose;
  }
  if(m.translation[2] <= 0.0 || m.translation[2] > maxCameraHeight || std::fabs(m.translation[0]) > 10 ||
     std::fabs(m.translation[1]) > 10)
  {
    detail = "camera position (" + std::to_string(m.translation[0]) + ", " + std::to_string(m.translation[1]) +
             ", " + std::to_string(m.translation[2]) + ") m is implausible";
    return RejectReason::badPose;
  }
  return RejectReason::none;
}

bool ImageReceiver::convertPixels(const spl::image_t& m, const uint8_t* px, std::string& detail)
{
  nv12Y_.release();  // they would point into the previous message's bytes
  nv12UV_.release();
  if(m.pixel_format == spl::image_t::FORMAT_YUYV)
  {
    // the camera's own format: the image is the message's bytes (row stride kept), no copy
    yuyv_ = cv::Mat(m.height, m.width, CV_8UC2, const_cast<uint8_t*>(px), std::size_t(m.row_stride));
    return true;
  }
  if(m.pixel_format == spl::image_t::FORMAT_NV12)
  {
    // the other camera layout the modules read: both planes stay in the message's bytes
    const eeball::Nv12Planes p = eeball::nv12View(const_cast<uint8_t*>(px), m.width, m.height, std::size_t(m.row_stride));
    nv12Y_ = p.y;
    nv12UV_ = p.uv;
    yuyv_.release();
    return true;
  }
  // the other formats are converted into a buffer of our own, reused across frames (yuyv_ may point
  // into the previous message's bytes: never write through it)
  switch(m.pixel_format)
  {
    case spl::image_t::FORMAT_RGB8:
    case spl::image_t::FORMAT_BGR8:
    {
      const cv::Mat rgb(m.height, m.width, CV_8UC3, const_cast<uint8_t*>(px), m.row_stride);
      if(m.pixel_format == spl::image_t::FORMAT_BGR8)
        eeball::bgrToYuyv(rgb, owned_);
      else
        eeball::rgbToYuyv(rgb, owned_);
      yuyv_ = owned_;
      return true;
    }
    case spl::image_t::FORMAT_GRAY8:
    {
      const cv::Mat gray(m.height, m.width, CV_8UC1, const_cast<uint8_t*>(px), m.row_stride);
      eeball::grayToYuyv(gray, owned_);
      yuyv_ = owned_;
      return true;
    }
    case spl::image_t::FORMAT_MJPEG:
    {
      const cv::Mat buf(1, m.size, CV_8UC1, const_cast<uint8_t*>(px));
      try
      {
        scratch_ = cv::imdecode(buf, cv::IMREAD_COLOR);
      }
      catch(const cv::Exception&)
      {
        scratch_.release();
      }
      if(scratch_.empty() || scratch_.cols != m.width || scratch_.rows != m.height)
      {
        detail = scratch_.empty() ? "MJPEG data does not decode"
                                  : "MJPEG decodes to " + std::to_string(scratch_.cols) + "x" +
                                        std::to_string(scratch_.rows) + ", header says " + std::to_string(m.width) +
                                        "x" + std::to_string(m.height);
        return false;
      }
      eeball::bgrToYuyv(scratch_, owned_);  // imdecode gives BGR
      yuyv_ = owned_;
      return true;
    }
  }
  return false;
}

void ImageReceiver::init() { checkPose_ = chosenToProvide("CameraMatrix"); }

void ImageReceiver::update(ImageStatus& status)
{
  status = ImageStatus{};
  accepted_ = false;
  const IncomingImage& in = theIncomingImage;
  if(in.size > std::size_t(maxMessageBytes))
  {
    status.reason = RejectReason::tooLarge;
    status.detail = std::to_string(in.size) + " bytes > maxMessageBytes " + std::to_string(maxMessageBytes);
    return;
  }
  status.reason = decode(in.data, in.size, msg_, pixels_, status.detail);
  if(status.reason != RejectReason::none)
    return;
  status.frameId = msg_.frame_id;
  status.utime = msg_.utime;
  status.reason = validate(msg_, status.detail);
  if(status.reason != RejectReason::none)
    return;

  // Frame ids: a repeat or a slightly older id is stale; a big step back is a publisher restart.
  if(lastFrameId_)
  {
    const int64_t last = *lastFrameId_;
    if(msg_.frame_id == last)
    {
      status.reason = RejectReason::duplicateFrame;
      status.detail = "frame_id " + std::to_string(msg_.frame_id) + " again";
      return;
    }
    // unsigned difference: frame ids are attacker-controlled and may sit at the ends of int64
    if(msg_.frame_id < last && static_cast<uint64_t>(last) - static_cast<uint64_t>(msg_.frame_id) <=
                                   static_cast<uint64_t>(reorderWindow))
    {
      status.reason = RejectReason::outOfOrder;
      status.detail = "frame_id " + std::to_string(msg_.frame_id) + " after " + std::to_string(last);
      return;
    }
    status.frameIdJump = last == INT64_MAX || msg_.frame_id != last + 1;
  }
  if(!convertPixels(msg_, pixels_, status.detail))
  {
    status.reason = RejectReason::sizeMismatch;
    return;
  }
  lastFrameId_ = msg_.frame_id;
  status.accepted = accepted_ = true;
}

void ImageReceiver::update(Image& image)
{
  image.valid = accepted_;
  if(!accepted_)
  {
    image.releasePixels();  // they may point into the previous message's bytes, which are gone
    return;                 // valid=false tells every consumer to skip
  }
  image.utime = msg_.utime;
  image.frameId = msg_.frame_id;
  image.camera = static_cast<CameraId>(msg_.camera);
  // headers: the pixels stay where they are (the message, or owned_)
  if(msg_.pixel_format == spl::image_t::FORMAT_NV12)
    image.setNv12(nv12Y_, nv12UV_);
  else
    image.setYuyv(yuyv_);
}

void ImageReceiver::update(CameraInfo& info)
{
  info.valid = accepted_;
  if(!accepted_)
    return;
  info.camera = static_cast<CameraId>(msg_.camera);
  info.width = msg_.width;
  info.height = msg_.height;
  info.fx = msg_.fx;
  info.fy = msg_.fy;
  info.cx = msg_.cx;
  info.cy = msg_.cy;
}

void ImageReceiver::update(CameraMatrix& matrix)
{
  matrix.valid = accepted_;
  if(!accepted_)
    return;
  matrix.setPose(msg_.rotation, msg_.translation);
}

MAKE_MODULE(ImageReceiver)
