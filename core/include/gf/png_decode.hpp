#pragma once
/// @file png_decode.hpp
/// A fast path for the PNG files datasets are made of, decoded with libdeflate instead of OpenCV's libpng and zlib.
///
/// A dataset of 640x480 RGB PNGs spends most of a `gestureflow compare` decoding them: zlib's inflate alone is ~70%
/// of cv::imdecode's 3.8 ms a frame. libdeflate inflates a whole buffer in one call, about 1.6x faster, and the
/// rest (the five PNG row filters, RGB to BGR) is a few lines. The fast path takes only files it can decode exactly
/// as cv::imdecode does and leaves every other file to OpenCV, unchanged, errors and all:
/// - 8-bit grey, grey + alpha, RGB or RGBA, not interlaced (no palette, no 16-bit, no tRNS chunk);
/// - IHDR first, the IDAT chunks in one run, then IEND; every chunk's CRC right; besides those only chunks OpenCV's
///   decode ignores (tEXt, zTXt, iTXt, tIME, pHYs, gAMA, cHRM, sRGB, iCCP, sBIT, bKGD);
/// - one zlib stream that fills the image exactly, with no bytes after it, a window its distances cannot exceed and
///   row filters 0-4.
/// Alpha is dropped and grey is copied to B, G and R, as cv::imdecode does; a colour file asked for in grey is left
/// to OpenCV (libpng's own weighting). tests/io/png_decode_test.cpp and the differential fuzz target
/// (tests/fuzz/fuzz_image_decode.cpp) check the pixels against cv::imdecode.
#include <cstddef>

#include <opencv2/core.hpp>

#include "gf/types.hpp"

namespace gf {

/// Decodes `bytes` to the image cv::imdecode(bytes, grey ? IMREAD_GRAYSCALE : IMREAD_COLOR) gives, pixel for pixel,
/// and returns true; returns false with `out` untouched for any file the fast path does not take (see above): the
/// caller then decodes it with OpenCV. `out` is reused when it already has the size and type. Never throws (but
/// std::bad_alloc). Thread-safe: each thread keeps its own decompressor and buffers.
GF_API bool decode_png_fast(const unsigned char* bytes, std::size_t n, bool grey, cv::Mat& out);

}  // namespace gf
