#pragma once
/// @file image_decode.hpp
/// Decoding an image file's bytes with a pixel cap checked first: the width and height the header declares (PNG,
/// JPEG, BMP, GIF) are read without decoding, so a small file that declares 30000 x 30000 is refused before the
/// decoder allocates for it. ImageFolderSource reads every dataset image through it; tests/fuzz fuzzes it.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "gf/types.hpp"

namespace gf {

/// The (width, height) an image header declares, from its bytes; nothing for another format or a header that
/// cannot be read (the decoder then says what is wrong).
GF_API std::optional<std::pair<std::uint64_t, std::uint64_t>> declared_image_size(const unsigned char* bytes, std::size_t n);

struct DecodedImage {
  cv::Mat bgr;        ///< empty when refused or undecodable
  bool over_cap = false;  ///< refused: the header declares more pixels than the cap (declared_w x declared_h)
  std::uint64_t declared_w = 0, declared_h = 0;
  std::string error;  ///< the decoder's exception text, if it threw
};

/// "PNG", "JPEG", "BMP", "TIFF", "WebP" or "PNM" from the file's signature; nullptr for anything else.
GF_API const char* image_format(const unsigned char* bytes, std::size_t n);

/// Decodes to 8-bit BGR (16-bit, grey and 4-channel images are converted), refusing images whose header declares
/// more than `max_pixels` pixels and files of any other format than image_format() names (OpenCV would otherwise
/// choose among all its decoders by content, DICOM and JPEG 2000 included). Never throws.
/// PNGs go through decode_png_fast (gf/png_decode.hpp) first: the same pixels, 1.8x as fast for an RGB photo.
GF_API DecodedImage decode_image(const std::vector<unsigned char>& bytes, double max_pixels);

/// A truth mask's bytes as 8-bit grey (cv::imdecode with IMREAD_GRAYSCALE, through decode_png_fast for PNGs), for
/// an image of size `expect`: empty when undecodable, of a format image_format() does not name, or of another size.
/// A header that declares another size is refused before decoding, so a mask cannot allocate past its image.
GF_API cv::Mat decode_mask(const std::vector<unsigned char>& bytes, cv::Size expect);

}  // namespace gf
