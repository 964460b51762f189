// SPDX-License-Identifier: MIT
#pragma once
// Test helpers for the plot tests: a small PNG decoder (inflate after RFC 1951, in the manner of
// zlib's contrib/puff, plus PNG unfiltering) to look at the pixels of a written figure, and a
// minimal XML well-formedness check for SVG. Test code only: no error recovery, throws on
// anything unexpected.
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace vibroimpact::plot::test {

inline std::string read_file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ---- inflate (RFC 1950 zlib wrapper around RFC 1951 deflate) ----
class Inflater {
 public:
  explicit Inflater(const std::vector<std::uint8_t>& in) : in_(in) {}

  std::vector<std::uint8_t> run() {
    if (in_.size() < 2 || (in_[0] & 0x0f) != 8) throw std::runtime_error("not a zlib stream");
    pos_ = 2;
    int last = 0;
    do {
      last = bits(1);
      const int type = bits(2);
      if (type == 0) stored();
      else if (type == 1) fixed();
      else if (type == 2) dynamic();
      else throw std::runtime_error("bad deflate block type");
    } while (!last);
    return out_;
  }

 private:
  struct Huffman {
    std::vector<int> count = std::vector<int>(16, 0), symbol;
  };

  int bits(int need) {
    long value = bit_buffer_;
    while (bit_count_ < need) {
      if (pos_ >= in_.size()) throw std::runtime_error("deflate stream ends early");
      value |= static_cast<long>(in_[pos_++]) << bit_count_;
      bit_count_ += 8;
    }
    bit_buffer_ = static_cast<int>(value >> need);
    bit_count_ -= need;
    return static_cast<int>(value & ((1L << need) - 1));
  }

  void stored() {
    bit_buffer_ = 0;
    bit_count_ = 0;
    if (pos_ + 4 > in_.size()) throw std::runtime_error("stored block truncated");
    const unsigned len = in_[pos_] | (in_[pos_ + 1] << 8);
    pos_ += 4;
    if (pos_ + len > in_.size()) throw std::runtime_error("stored block truncated");
    out_.insert(out_.end(), in_.begin() + static_cast<long>(pos_), in_.begin() + static_cast<long>(pos_ + len));
    pos_ += len;
  }

  static Huffman build(const int* lengths, int n) {
    Huffman h;
    h.symbol.assign(static_cast<std::size_t>(n), 0);
    for (int s = 0; s < n; ++s) h.count[static_cast<std::size_t>(lengths[s])]++;
    std::vector<int> offsets(16, 0);
    for (int len = 1; len < 15; ++len) offsets[len + 1] = offsets[len] + h.count[len];
    for (int s = 0; s < n; ++s)
      if (lengths[s] != 0) h.symbol[static_cast<std::size_t>(offsets[lengths[s]]++)] = s;
    return h;
  }

  int decode(const Huffman& h) {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len <= 15; ++len) {
      code |= bits(1);
      const int count = h.count[len];
      if (code - count < first) return h.symbol[static_cast<std::size_t>(index + (code - first))];
      index += count;
      first += count;
      first <<= 1;
      code <<= 1;
    }
    throw std::runtime_error("bad Huffman code");
  }

  void codes(const Huffman& lengths, const Huffman& distances) {
    static const int len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                     31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const int len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static const int dist_base[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                      33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                      1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static const int dist_extra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    while (true) {
      int symbol = decode(lengths);
      if (symbol < 256) {
        out_.push_back(static_cast<std::uint8_t>(symbol));
      } else if (symbol == 256) {
        return;
      } else {
        symbol -= 257;
        if (symbol >= 29) throw std::runtime_error("bad length symbol");
        const int len = len_base[symbol] + bits(len_extra[symbol]);
        const int d = decode(distances);
        if (d >= 30) throw std::runtime_error("bad distance symbol");
        const std::size_t dist = static_cast<std::size_t>(dist_base[d] + bits(dist_extra[d]));
        if (dist > out_.size()) throw std::runtime_error("distance too far back");
        for (int i = 0; i < len; ++i) out_.push_back(out_[out_.size() - dist]);
      }
    }
  }

  void fixed() {
    int lengths[288 + 30];
    for (int s = 0; s < 144; ++s) lengths[s] = 8;
    for (int s = 144; s < 256; ++s) lengths[s] = 9;
    for (int s = 256; s < 280; ++s) lengths[s] = 7;
    for (int s = 280; s < 288; ++s) lengths[s] = 8;
    for (int s = 0; s < 30; ++s) lengths[288 + s] = 5;
    codes(build(lengths, 288), build(lengths + 288, 30));
  }

  void dynamic() {
    static const int order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    const int nlen = bits(5) + 257, ndist = bits(5) + 1, ncode = bits(4) + 4;
    int lengths[320] = {};
    for (int i = 0; i < ncode; ++i) lengths[order[i]] = bits(3);
    const Huffman code_lengths = build(lengths, 19);
    int index = 0;
    while (index < nlen + ndist) {
      int symbol = decode(code_lengths);
      if (symbol < 16) {
        lengths[index++] = symbol;
      } else {
        int len = 0, repeat = 0;
        if (symbol == 16) {
          if (index == 0) throw std::runtime_error("repeat with no previous length");
          len = lengths[index - 1];
          repeat = 3 + bits(2);
        } else if (symbol == 17) {
          repeat = 3 + bits(3);
        } else {
          repeat = 11 + bits(7);
        }
        if (index + repeat > nlen + ndist) throw std::runtime_error("too many lengths");
        while (repeat--) lengths[index++] = len;
      }
    }
    codes(build(lengths, nlen), build(lengths + nlen, ndist));
  }

  const std::vector<std::uint8_t>& in_;
  std::size_t pos_ = 0;
  int bit_buffer_ = 0, bit_count_ = 0;
  std::vector<std::uint8_t> out_;
};

// ---- PNG ----
struct PngImage {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0, channels = 0;
  std::vector<std::uint8_t> pixels;  // height * width * channels, unfiltered
};

inline std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

inline bool has_png_signature(const std::string& bytes) {
  return bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

/// Decodes an 8-bit, non-interlaced grey / RGB / grey-alpha / RGBA PNG. Throws otherwise.
inline PngImage decode_png(const std::string& bytes) {
  if (!has_png_signature(bytes)) throw std::runtime_error("no PNG signature");
  PngImage image;
  std::vector<std::uint8_t> compressed;
  std::size_t at = 8;
  bool header = false, end = false;
  int interlace = 0;
  while (at + 12 <= bytes.size() && !end) {
    const std::uint32_t length = be32(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    const std::size_t data = at + 8;
    if (data + length + 4 > bytes.size()) throw std::runtime_error("PNG chunk truncated");
    if (type == "IHDR") {
      image.width = be32(bytes, data);
      image.height = be32(bytes, data + 4);
      image.bit_depth = static_cast<unsigned char>(bytes[data + 8]);
      image.colour_type = static_cast<unsigned char>(bytes[data + 9]);
      interlace = static_cast<unsigned char>(bytes[data + 12]);
      header = true;
    } else if (type == "IDAT") {
      compressed.insert(compressed.end(), bytes.begin() + static_cast<long>(data),
                        bytes.begin() + static_cast<long>(data + length));
    } else if (type == "IEND") {
      end = true;
    }
    at = data + length + 4;
  }
  if (!header || !end) throw std::runtime_error("PNG without IHDR or IEND");
  if (image.bit_depth != 8 || interlace != 0) throw std::runtime_error("unsupported PNG bit depth / interlace");
  switch (image.colour_type) {
    case 0: image.channels = 1; break;
    case 2: image.channels = 3; break;
    case 4: image.channels = 2; break;
    case 6: image.channels = 4; break;
    default: throw std::runtime_error("unsupported PNG colour type");
  }
  const std::vector<std::uint8_t> raw = Inflater(compressed).run();
  const std::size_t stride = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
  if (raw.size() < (stride + 1) * image.height) throw std::runtime_error("PNG image data too short");
  image.pixels.assign(stride * image.height, 0);
  const std::size_t bpp = static_cast<std::size_t>(image.channels);
  for (std::size_t y = 0; y < image.height; ++y) {
    const int filter = raw[y * (stride + 1)];
    const std::uint8_t* src = &raw[y * (stride + 1) + 1];
    std::uint8_t* row = &image.pixels[y * stride];
    const std::uint8_t* up = y > 0 ? &image.pixels[(y - 1) * stride] : nullptr;
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= bpp ? row[i - bpp] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= bpp) ? up[i - bpp] : 0;
      int predictor = 0;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predictor = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: throw std::runtime_error("bad PNG filter type");
      }
      row[i] = static_cast<std::uint8_t>(src[i] + predictor);
    }
  }
  return image;
}

struct PixelStatistics {
  std::size_t distinct_colours = 0;
  double non_background_fraction = 0.0;  // pixels differing from the top-left pixel
};

inline PixelStatistics pixel_statistics(const PngImage& image) {
  std::set<std::uint32_t> colours;
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  const std::size_t ch = static_cast<std::size_t>(image.channels);
  auto colour_at = [&](std::size_t i) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < ch; ++k) v = (v << 8) | image.pixels[i * ch + k];
    return v;
  };
  const std::uint32_t background = colour_at(0);
  std::size_t different = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = colour_at(i);
    if (colours.size() < 100000) colours.insert(v);
    if (v != background) ++different;
  }
  return {colours.size(), static_cast<double>(different) / static_cast<double>(n)};
}

// ---- SVG / XML ----
struct XmlCheck {
  bool well_formed = false;
  std::string root;  // name of the root element
  std::string root_width, root_height;
  std::string error;
};

/// Well-formedness of the tag structure: tags nest and close, attributes are quoted, one root.
inline XmlCheck check_xml(const std::string& text) {
  XmlCheck result;
  std::vector<std::string> stack;
  std::size_t i = 0;
  bool root_closed = false;
  auto fail = [&](const std::string& why) {
    result.error = why + " at offset " + std::to_string(i);
    return result;
  };
  while (i < text.size()) {
    if (text[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(text[i]))) return fail("text outside the root");
      ++i;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      const auto e = text.find("-->", i + 4);
      if (e == std::string::npos) return fail("unterminated comment");
      i = e + 3;
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      const auto e = text.find("]]>", i + 9);
      if (e == std::string::npos) return fail("unterminated CDATA");
      i = e + 3;
    } else if (text.compare(i, 2, "<?") == 0) {
      const auto e = text.find("?>", i + 2);
      if (e == std::string::npos) return fail("unterminated processing instruction");
      i = e + 2;
    } else if (text.compare(i, 2, "<!") == 0) {
      // DOCTYPE, possibly with an internal subset in brackets.
      int depth = 0;
      std::size_t k = i + 2;
      for (; k < text.size(); ++k) {
        if (text[k] == '[') ++depth;
        else if (text[k] == ']') --depth;
        else if (text[k] == '>' && depth == 0) break;
      }
      if (k >= text.size()) return fail("unterminated declaration");
      i = k + 1;
    } else if (text.compare(i, 2, "</") == 0) {
      const auto e = text.find('>', i);
      if (e == std::string::npos) return fail("unterminated end tag");
      std::string name = text.substr(i + 2, e - i - 2);
      while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
      if (stack.empty() || stack.back() != name) return fail("end tag </" + name + "> does not match");
      stack.pop_back();
      if (stack.empty()) root_closed = true;
      i = e + 1;
    } else {
      std::size_t k = i + 1;
      while (k < text.size() && !std::isspace(static_cast<unsigned char>(text[k])) && text[k] != '>' && text[k] != '/')
        ++k;
      const std::string name = text.substr(i + 1, k - i - 1);
      if (name.empty()) return fail("empty tag name");
      if (root_closed) return fail("second root element <" + name + ">");
      const bool is_root = stack.empty();
      // Attributes: name = "value" | 'value'.
      while (true) {
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size()) return fail("unterminated tag <" + name + ">");
        if (text[k] == '>' || text.compare(k, 2, "/>") == 0) break;
        const std::size_t a = k;
        while (k < text.size() && text[k] != '=' && !std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        const std::string attribute = text.substr(a, k - a);
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size() || text[k] != '=') return fail("attribute " + attribute + " without value");
        ++k;
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size() || (text[k] != '"' && text[k] != '\'')) return fail("unquoted attribute " + attribute);
        const char quote = text[k];
        const auto close = text.find(quote, k + 1);
        if (close == std::string::npos) return fail("unterminated attribute " + attribute);
        const std::string value = text.substr(k + 1, close - k - 1);
        if (value.find('<') != std::string::npos) return fail("'<' in attribute " + attribute);
        if (is_root && attribute == "width") result.root_width = value;
        if (is_root && attribute == "height") result.root_height = value;
        k = close + 1;
      }
      if (is_root) result.root = name;
      if (text[k] == '>') {
        stack.push_back(name);
        i = k + 1;
      } else {
        if (is_root) root_closed = true;
        i = k + 2;
      }
    }
  }
  if (!stack.empty()) return fail("unclosed element <" + stack.back() + ">");
  if (result.root.empty()) return fail("no root element");
  result.well_formed = true;
  return result;
}

}  // namespace vibroimpact::plot::test
