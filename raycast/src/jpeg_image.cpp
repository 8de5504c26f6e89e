// libjpeg's error handling is longjmp-based: its error_exit must not return, so it jumps back
// to decodeJpeg's setjmp with the message formatted. Nothing with a destructor lives between the
// setjmp and a libjpeg call (the output vector is resized before, and only written through a
// pointer), so the jump skips no destructor.
#include "jpeg_image.h"

#include <csetjmp>
#include <cstdio>
#include <limits>

#include <jpeglib.h>

namespace vvrt {

namespace {

struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void errorExit(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}

// Warnings (msg_level -1) mean corrupt data libjpeg would decode anyway, possibly for a long
// time: refuse them. Trace messages (level >= 0) are ignored.
void emitMessage(j_common_ptr cinfo, int level) {
  if (level < 0) errorExit(cinfo);
}

void progress(j_common_ptr cinfo) {
  auto* d = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (d->is_decompressor && d->input_scan_number > kMaxJpegScans) {
    auto* e = reinterpret_cast<ErrorManager*>(cinfo->err);
    std::snprintf(e->message, sizeof e->message, "more than %d progressive scans", kMaxJpegScans);
    std::longjmp(e->jump, 1);
  }
}

}  // namespace

bool looksLikeJpeg(const std::uint8_t* bytes, std::size_t size) {
  return size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

bool decodeJpeg(const std::uint8_t* bytes, std::size_t size, int maxSide, std::size_t maxBytes, int& width, int& height,
                std::vector<std::uint8_t>& rgba, std::string* error) {
  if (size > std::size_t(std::numeric_limits<unsigned long>::max())) {
    *error = "JPEG too large";
    return false;
  }
  jpeg_decompress_struct cinfo{};
  ErrorManager err{};
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = errorExit;
  err.base.emit_message = emitMessage;
  jpeg_progress_mgr monitor{};
  monitor.progress_monitor = progress;
  // Set before the jump point and read after it: volatile, so a longjmp cannot leave them stale.
  volatile int stage = 0;  // 1: created, 2: size checked
  if (setjmp(err.jump)) {
    const int reached = stage;
    if (reached >= 1) jpeg_destroy_decompress(&cinfo);
    *error = std::string("JPEG: ") + err.message;
    return false;
  }
  jpeg_create_decompress(&cinfo);
  stage = 1;
  cinfo.progress = &monitor;
  jpeg_mem_src(&cinfo, bytes, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  const JDIMENSION w = cinfo.image_width, h = cinfo.image_height;
  if (w < 1 || h < 1 || w > JDIMENSION(maxSide) || h > JDIMENSION(maxSide) ||
      std::size_t(w) * std::size_t(h) * 4 > maxBytes) {
    jpeg_destroy_decompress(&cinfo);
    *error = "JPEG is " + std::to_string(w) + "x" + std::to_string(h) + ", outside the limit of 1.." +
             std::to_string(maxSide) + " a side or " + std::to_string(maxBytes) + " bytes decoded";
    return false;
  }
  stage = 2;
  rgba.assign(std::size_t(w) * std::size_t(h) * 4, 255);  // before the decode: no allocation after
  cinfo.out_color_space = JCS_EXT_RGBA;                   // libjpeg-turbo's extension: alpha 255
  jpeg_start_decompress(&cinfo);
  std::uint8_t* out = rgba.data();
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = out + std::size_t(cinfo.output_scanline) * std::size_t(w) * 4;
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  width = int(w);
  height = int(h);
  return true;
}

}  // namespace vvrt
