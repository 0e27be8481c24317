#include "json_text.hpp"

#include "roadloop/scene/io.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <system_error>
#include <unordered_set>

namespace roadloop::scene::detail {
namespace {

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}
bool isWordChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || isDigit(c) || c == '_';
}

std::string hexByte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned>(c));
  return buf;
}

/// Length of the UTF-8 sequence at p (1 to 4), or 0 with `problem` set when it is invalid.
std::size_t utf8Sequence(const unsigned char* p, std::size_t available, std::string* problem) {
  const unsigned char c = p[0];
  if (c < 0x80) return 1;
  auto bad = [&](std::string what) {
    if (problem) *problem = "invalid UTF-8: " + what;
    return std::size_t{0};
  };
  if (c < 0xC0) return bad("unexpected continuation byte " + hexByte(c));
  if (c < 0xC2) return bad("overlong encoding (byte " + hexByte(c) + ")");
  if (c >= 0xF8) return bad("byte " + hexByte(c) + " never occurs in UTF-8");
  if (c >= 0xF5) return bad("code point above U+10FFFF (byte " + hexByte(c) + ")");
  const std::size_t length = c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
  for (std::size_t i = 1; i < length; ++i) {
    if (i >= available || (p[i] & 0xC0) != 0x80) {
      return bad("truncated sequence (byte " + hexByte(c) + " needs " + std::to_string(length - 1) +
                 " continuation bytes)");
    }
  }
  const unsigned char b1 = p[1];
  if ((c == 0xE0 && b1 < 0xA0) || (c == 0xF0 && b1 < 0x90)) {
    return bad("overlong encoding (bytes " + hexByte(c) + " " + hexByte(b1) + ")");
  }
  if (c == 0xED && b1 >= 0xA0) return bad("encoded surrogate (U+D800 to U+DFFF)");
  if (c == 0xF4 && b1 >= 0x90) return bad("code point above U+10FFFF");
  return length;
}

void appendUtf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

bool isIdentifier(std::string_view s) {
  if (s.empty() || isDigit(s[0])) return false;
  return std::all_of(s.begin(), s.end(), isWordChar);
}

bool isSpace(char c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

const char* skipSpaces(const char* p, const char* end) {
  while (p != end && isSpace(*p)) ++p;
  return p;
}

/// 10^0 .. 10^22: every one exact in a double.
constexpr double kPowersOf10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

#if LDBL_MANT_DIG == 64
/// 10^0 .. 10^22 in x87 extended precision (exact: 5^22 < 2^64).
constexpr long double kPowersOf10Extended[] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,  1e10L, 1e11L,
    1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L};
#endif

/// The run of ASCII digits that begins the 8 bytes at p: how many (0 to 8), and their value
/// in `value`. One SWAR conversion: the digits moved to the top of a word whose lower bytes
/// (leading zeros) are 0, then pairs, quads and the eight by multiplications of packed bytes.
inline int leadingDigits(const char* p, std::uint64_t& value) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);                    // little-endian: the first byte the lowest
  const std::uint64_t x = v ^ 0x3030303030303030;  // a digit byte is now its value, 0..9
  // The high bit of each byte that is no digit: x >= 10 (then x + 0x76 >= 0x80) or x >= 0x80.
  // A carry out of a byte >= 0x8A can spoil the flags above it, never below the first one.
  const std::uint64_t flags = ((x + 0x7676767676767676) | x) & 0x8080808080808080;
  const int count = flags == 0 ? 8 : std::countr_zero(flags) / 8;
  if (count == 0) return 0;
  std::uint64_t d = x << (8 * (8 - count));  // the digits on top, zeros below
  d = d * 10 + (d >> 8);                     // each byte pair's low byte: 10 * first + second
  d = (((d & 0x000000FF000000FF) * (100 + (std::uint64_t{1000000} << 32))) +
       (((d >> 16) & 0x000000FF000000FF) * (1 + (std::uint64_t{10000} << 32)))) >>
      32;
  value = static_cast<std::uint32_t>(d);
  return count;
}

/// 10^0 .. 10^8 as integers.
constexpr std::uint64_t kIntPowersOf10[] = {1,      10,      100,      1000,     10000,
                                            100000, 1000000, 10000000, 100000000};

/// The JSON number at p (RFC 8259 grammar exactly), its value in `out` as std::from_chars reads
/// its text (so as JsonReader::number() does); the end of its text, or nullptr when p holds no
/// JSON number or one a double cannot hold (out of range). A decimal of at most 19 significant
/// digits whose power of ten is within 10^±22 is one multiplication or division: exact
/// operands, so correctly rounded like from_chars, in doubles when the mantissa is below 2^53
/// (Clinger's fast path); else in x87 extended precision (a 64-bit mantissa holds any 19
/// digits), rounded to double unless the 11 bits below a double's lie within one unit of a
/// halfway point, where rounding twice could differ from rounding once. Anything else goes to
/// from_chars.
const char* scanJsonNumber(const char* p, const char* end, double& out) {
  const char* const first = p;
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  if (p == end) return nullptr;
  std::uint64_t mantissa = 0;  // wraps past 19 digits: then unused
  // Appends the digits at p to the mantissa, eight at a time where it can; how many.
  const auto digits = [&] {
    const char* const start = p;
    if constexpr (std::endian::native == std::endian::little) {
      while (end - p >= 8) {
        std::uint64_t value = 0;
        const int count = leadingDigits(p, value);
        mantissa = mantissa * kIntPowersOf10[count] + value;
        p += count;
        if (count < 8) return p - start;
      }
    }
    for (; p != end && isDigit(*p); ++p) mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    return p - start;
  };
  // Digits taken into the mantissa (a leading "0." adds none; the fraction's leading zeros do,
  // which only sends a long tiny number to from_chars).
  long long significant = 0;
  if (*p == '0') {
    ++p;
  } else if (isDigit(*p)) {
    significant = digits();
  } else {
    return nullptr;
  }
  long long exponent = 0;
  if (p != end && *p == '.') {
    ++p;
    if (p == end || !isDigit(*p)) return nullptr;
    const long long fraction = digits();
    significant += fraction;
    exponent = -fraction;
  }
  if (significant <= 19 && exponent >= -22 && exponent <= 22) {
    if (mantissa <= (std::uint64_t{1} << 53)) {
      double v = static_cast<double>(mantissa);
      v = exponent < 0 ? v / kPowersOf10[-exponent] : v * kPowersOf10[exponent];
      out = negative ? -v : v;
      return p;
    }
#if LDBL_MANT_DIG == 64
    long double v = static_cast<long double>(mantissa);
    v = exponent < 0 ? v / kPowersOf10Extended[-exponent] : v * kPowersOf10Extended[exponent];
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);  // the 64-bit mantissa, leading bit included
    const std::uint64_t below = bits & 0x7FF;
    if (below < 0x3FF || below > 0x401) {
      const double d = static_cast<double>(v);
      out = negative ? -d : d;
      return p;
    }
#endif
  }
  const auto [ptr, ec] = std::from_chars(first, p, out);
  return ec == std::errc() && ptr == p ? p : nullptr;
}

}  // namespace

bool KeySet::insert(const std::string& key) {
  if (count_ <= kInline) {
    for (std::size_t i = 0; i < count_; ++i) {
      if (small_[i] == key) return false;
    }
    if (count_ < kInline) {
      small_[count_++] = key;
      return true;
    }
    for (std::string& k : small_) large_.insert(std::move(k));
    ++count_;  // past kInline: the hash set holds them all from now on
  }
  return large_.insert(key).second;
}

std::string JsonPath::str() const {
  std::vector<const JsonPath*> steps;
  for (const JsonPath* p = this; p->parent_ != nullptr; p = p->parent_) steps.push_back(p);
  if (steps.empty()) return "(root)";
  std::string out;
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    const JsonPath& step = **it;
    if (step.isIndex_) {
      out += '[';
      out += std::to_string(step.index_);
      out += ']';
    } else if (isIdentifier(step.key_)) {
      if (!out.empty()) out += '.';
      out += step.key_;
    } else {
      out += '[';
      appendQuoted(out, step.key_);
      out += ']';
    }
  }
  return out;
}

std::string_view kindName(JsonKind kind) {
  switch (kind) {
    case JsonKind::Null:
      return "null";
    case JsonKind::Boolean:
      return "a boolean";
    case JsonKind::Number:
      return "a number";
    case JsonKind::String:
      return "a string";
    case JsonKind::Array:
      return "an array";
    case JsonKind::Object:
      return "an object";
  }
  return "a value";
}

JsonReader::JsonReader(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {
  // A byte order mark is not part of the document: offsets, lines and columns start after it.
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
}

JsonReader::JsonReader(JsonSource& source, std::string file)
    : file_(std::move(file)), source_(&source) {
  // Enough of the text to know whether it starts with a byte order mark.
  text_ = source_->more(0);
  while (text_.size() < 3 && !source_->done()) text_ = source_->more(0);
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") {
    bom_ = 3;
    text_.remove_prefix(3);
  }
  readOnAt();
}

void JsonReader::readOnAt() {
  const std::size_t slack = source_->slack();
  refillAt_ = source_->done()        ? static_cast<std::size_t>(-1)
              : text_.size() > slack ? text_.size() - slack
                                     : 0;
}

void JsonReader::refill() {
  // Keep the slack behind too: a value's text (a number's, for its message) stays readable
  // while it is read.
  const std::size_t slack = source_->slack();
  const std::size_t keep = pos_ > slack ? pos_ - slack : 0;
  do {
    text_ = source_->more(keep + bom_).substr(bom_);
  } while (!source_->done() && text_.size() - pos_ <= slack);
  readOnAt();
}

void JsonReader::fail(std::size_t offset, const JsonPath& path, std::string_view message) const {
  // A streamed text's message would need the bytes given back: the whole text is read again.
  if (source_) throw StreamLost{};
  offset = std::min(offset, text_.size());
  std::size_t line = 1;
  std::size_t lineStart = 0;
  const char* data = text_.data();
  const char* end = data + offset;
  for (const char* p = data;
       (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)))) !=
       nullptr;
       ++p) {
    ++line;
    lineStart = static_cast<std::size_t>(p - data) + 1;
  }
  std::size_t column = 1;
  for (std::size_t i = lineStart; i < offset; ++i) {
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  }
  auto clampInt = [](std::size_t v) {
    return static_cast<int>(std::min<std::size_t>(v, static_cast<std::size_t>(INT_MAX)));
  };
  throw FileError(FileError::Kind::Parse, file_, clampInt(line), clampInt(column), path.str(),
                  std::string(message));
}

void JsonReader::seek(std::size_t offset, int depth) {
  if (source_ && offset + bom_ < source_->keptFrom()) throw StreamLost{};
  pos_ = std::min(offset, text_.size());
  depth_ = depth;
}

std::size_t JsonReader::sizeHint(std::size_t offset) const {
  const auto it = arraySizes_.find(offset);
  return it == arraySizes_.end() ? 0 : it->second;
}

void JsonReader::failLiteral(std::size_t at, const JsonPath& path) const {
  std::size_t end = at;
  if (end < text_.size() && (text_[end] == '-' || text_[end] == '+')) ++end;
  while (end < text_.size() && isWordChar(text_[end]) && end - at < 40) ++end;
  const std::string_view word = text_.substr(at, end - at);
  std::string lower(word);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c + 32) : c; });
  if (!lower.empty() && (lower[0] == '-' || lower[0] == '+')) lower.erase(0, 1);
  std::string message = "invalid literal " + jsonQuote(word);
  if (lower == "nan" || lower == "inf" || lower == "infinity" || lower == "nanq" ||
      lower == "nans" || lower == "snan" || lower == "qnan") {
    message += " (NaN and Infinity are not JSON numbers)";
  } else if (lower == "none" || lower == "undefined") {
    message += " (did you mean null?)";
  }
  fail(at, path, message);
}

JsonKind JsonReader::peek(const JsonPath& path) {
  skipWhitespace();
  if (pos_ >= text_.size()) fail(pos_, path, "unexpected end of input; expected a value");
  const char c = text_[pos_];
  auto literal = [&](std::string_view word, JsonKind kind) {
    if (text_.substr(pos_, word.size()) != word ||
        (pos_ + word.size() < text_.size() && isWordChar(text_[pos_ + word.size()]))) {
      failLiteral(pos_, path);
    }
    return kind;
  };
  switch (c) {
    case '{':
      return JsonKind::Object;
    case '[':
      return JsonKind::Array;
    case '"':
      return JsonKind::String;
    case 't':
      return literal("true", JsonKind::Boolean);
    case 'f':
      return literal("false", JsonKind::Boolean);
    case 'n':
      return literal("null", JsonKind::Null);
    case '-':
      return JsonKind::Number;
    case '+': {
      if (pos_ + 1 < text_.size() && isDigit(text_[pos_ + 1])) {
        fail(pos_, path, "invalid number: a leading '+' is not allowed");
      }
      failLiteral(pos_, path);
    }
    case '.':
      fail(pos_, path, "invalid number: a digit must come before '.'");
    case '/':
      fail(pos_, path, "comments are not allowed in JSON");
    case '\'':
      fail(pos_, path, "strings must be in double quotes");
    case ']':
    case '}':
    case ',':
    case ':':
      fail(pos_, path, std::string("expected a value, got '") + c + "'");
    default:
      break;
  }
  if (isDigit(c)) return JsonKind::Number;
  if (isWordChar(c)) failLiteral(pos_, path);
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x80) {
    std::string problem;
    const std::size_t length = utf8Sequence(
        reinterpret_cast<const unsigned char*>(text_.data() + pos_), text_.size() - pos_, &problem);
    if (length == 0) fail(pos_, path, problem);
    fail(pos_, path, "unexpected character '" + std::string(text_.substr(pos_, length)) + "'");
  }
  if (byte < 0x20 || byte == 0x7F) fail(pos_, path, "unexpected byte " + hexByte(byte));
  fail(pos_, path, std::string("unexpected character '") + c + "'");
}

void JsonReader::failKind(const JsonPath& path, std::string_view what) {
  const JsonKind kind = peek(path);
  fail(pos_, path, "expected " + std::string(what) + ", got " + std::string(kindName(kind)));
}

JsonNumber JsonReader::scanNumber(const JsonPath& path) {
  const std::size_t begin = pos_;
  const std::size_t n = text_.size();
  std::size_t p = pos_;
  JsonNumber number;
  number.offset = begin;
  number.integer = true;
  if (text_[p] == '-') {
    ++p;
    if (p >= n || !isDigit(text_[p])) {
      if (p < n && isWordChar(text_[p])) failLiteral(begin, path);
      fail(begin, path, "invalid number: expected a digit after '-'");
    }
  }
  if (text_[p] == '0') {
    ++p;
    if (p < n && isDigit(text_[p]))
      fail(begin, path, "invalid number: leading zeros are not allowed");
  } else {
    while (p < n && isDigit(text_[p])) ++p;
  }
  if (p < n && text_[p] == '.') {
    number.integer = false;
    ++p;
    if (p >= n || !isDigit(text_[p])) fail(p, path, "invalid number: expected a digit after '.'");
    while (p < n && isDigit(text_[p])) ++p;
  }
  if (p < n && (text_[p] == 'e' || text_[p] == 'E')) {
    number.integer = false;
    number.exponent = true;
    ++p;
    if (p < n && (text_[p] == '+' || text_[p] == '-')) ++p;
    if (p >= n || !isDigit(text_[p]))
      fail(p, path, "invalid number: expected a digit in the exponent");
    while (p < n && isDigit(text_[p])) ++p;
  }
  if (p < n && (isWordChar(text_[p]) || text_[p] == '.')) {
    fail(p, path, std::string("invalid number: unexpected '") + text_[p] + "'");
  }
  number.text = text_.substr(begin, p - begin);
  pos_ = p;
  return number;
}

double JsonReader::toDouble(const JsonNumber& number, const JsonPath& path) const {
  double value = 0.0;
  const char* first = number.text.data();
  const char* last = first + number.text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc() && ptr == last) return value;
  if (ec != std::errc::result_out_of_range) fail(number.offset, path, "invalid number");
  // Out of range: decide between overflow and underflow by the decimal magnitude.
  std::string_view t = number.text;
  if (!t.empty() && t[0] == '-') t.remove_prefix(1);
  long long magnitude = 0;
  std::size_t i = 0;
  std::size_t intDigits = 0;
  while (i < t.size() && isDigit(t[i])) ++i, ++intDigits;
  if (!(intDigits == 1 && t[0] == '0')) {
    magnitude = static_cast<long long>(intDigits) - 1;
  } else {
    std::size_t zeros = 0;
    if (i < t.size() && t[i] == '.') {
      for (std::size_t j = i + 1; j < t.size() && t[j] == '0'; ++j) ++zeros;
    }
    magnitude = -static_cast<long long>(zeros) - 1;
  }
  const std::size_t e = t.find_first_of("eE");
  if (e != std::string_view::npos) {
    std::size_t j = e + 1;
    const bool negative = j < t.size() && t[j] == '-';
    if (j < t.size() && (t[j] == '-' || t[j] == '+')) ++j;
    long long exponent = 0;
    for (; j < t.size(); ++j) exponent = std::min(exponent * 10 + (t[j] - '0'), 1000000000LL);
    magnitude += negative ? -exponent : exponent;
  }
  fail(number.offset, path,
       magnitude >= 0 ? "number out of range (too large for a double)"
                      : "number out of range (too small: it would round to 0)");
}

JsonNumber JsonReader::number(const JsonPath& path) {
  if (peek(path) != JsonKind::Number) failKind(path, "a number");
  if (validated_) {
    // validate() checked this number's grammar and range: from_chars reads exactly its text
    // (the grammars agree on valid JSON numbers), which halves the work on large rings.
    JsonNumber n;
    n.offset = pos_;
    const char* first = text_.data() + pos_;
    const auto [ptr, ec] = std::from_chars(first, text_.data() + text_.size(), n.value);
    if (ec == std::errc()) {
      n.text = std::string_view(first, static_cast<std::size_t>(ptr - first));
      n.integer = true;
      for (const char c : n.text) {
        if (c == '.' || c == 'e' || c == 'E') {
          n.integer = false;
          n.exponent = n.exponent || c != '.';
        }
      }
      pos_ = static_cast<std::size_t>(ptr - text_.data());
      return n;
    }
  }
  JsonNumber n = scanNumber(path);
  n.value = toDouble(n, path);
  return n;
}

unsigned JsonReader::hex4(std::size_t at, const JsonPath& path) const {
  unsigned value = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (at + i >= text_.size()) fail(at + i, path, "invalid \\u escape: expected 4 hex digits");
    const char c = text_[at + i];
    unsigned digit = 0;
    if (isDigit(c)) {
      digit = static_cast<unsigned>(c - '0');
    } else if (c >= 'a' && c <= 'f') {
      digit = static_cast<unsigned>(c - 'a' + 10);
    } else if (c >= 'A' && c <= 'F') {
      digit = static_cast<unsigned>(c - 'A' + 10);
    } else {
      fail(at + i, path, "invalid \\u escape: expected 4 hex digits");
    }
    value = value * 16 + digit;
  }
  return value;
}

void JsonReader::scanEscape(std::string* out, const JsonPath& path) {
  const std::size_t at = pos_;  // the backslash
  const std::size_t p = at + 1;
  if (p >= text_.size()) fail(p, path, "unexpected end of input in a string");
  const char c = text_[p];
  char plain = 0;
  switch (c) {
    case '"':
      plain = '"';
      break;
    case '\\':
      plain = '\\';
      break;
    case '/':
      plain = '/';
      break;
    case 'b':
      plain = '\b';
      break;
    case 'f':
      plain = '\f';
      break;
    case 'n':
      plain = '\n';
      break;
    case 'r':
      plain = '\r';
      break;
    case 't':
      plain = '\t';
      break;
    case 'u':
      break;
    default:
      if (static_cast<unsigned char>(c) > 0x20 && static_cast<unsigned char>(c) < 0x7F) {
        fail(at, path, std::string("invalid escape \\") + c);
      }
      fail(at, path, "invalid escape");
  }
  if (plain != 0) {
    if (out) *out += plain;
    pos_ = p + 1;
    return;
  }
  unsigned cp = hex4(p + 1, path);
  std::size_t end = p + 5;
  auto unpaired = [&](unsigned unit) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "\\u%04x", unit);
    fail(at, path, std::string("unpaired surrogate ") + buf + " in a \\u escape");
  };
  if (cp >= 0xDC00 && cp <= 0xDFFF) unpaired(cp);
  if (cp >= 0xD800 && cp <= 0xDBFF) {
    if (end + 1 >= text_.size() || text_[end] != '\\' || text_[end + 1] != 'u') unpaired(cp);
    const unsigned low = hex4(end + 2, path);
    if (low < 0xDC00 || low > 0xDFFF) unpaired(cp);
    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    end += 6;
  }
  if (out) appendUtf8(*out, cp);
  pos_ = end;
}

std::size_t JsonReader::utf8Length(std::size_t at, const JsonPath& path) const {
  std::string problem;
  const std::size_t length = utf8Sequence(reinterpret_cast<const unsigned char*>(text_.data() + at),
                                          text_.size() - at, &problem);
  if (length == 0) fail(at, path, problem);
  return length;
}

void JsonReader::scanString(std::string* out, const JsonPath& path) {
  const std::size_t open = pos_;
  const std::size_t n = text_.size();
  std::size_t p = pos_ + 1;
  std::size_t segment = p;
  for (;;) {
    if (p >= n) fail(open, path, "unterminated string");
    const auto c = static_cast<unsigned char>(text_[p]);
    if (c == '"') {
      if (out) out->append(text_.substr(segment, p - segment));
      pos_ = p + 1;
      return;
    }
    if (c == '\\') {
      if (out) out->append(text_.substr(segment, p - segment));
      pos_ = p;
      scanEscape(out, path);
      p = segment = pos_;
    } else if (c < 0x20) {
      if (c == '\n')
        fail(open, path, "unterminated string (a line break in a string is written \\n)");
      char buf[64];
      std::snprintf(buf, sizeof buf, "control character U+%04X in a string must be escaped",
                    static_cast<unsigned>(c));
      fail(p, path, buf);
    } else if (c < 0x80) {
      ++p;
    } else {
      p += utf8Length(p, path);
    }
  }
}

std::string JsonReader::string(const JsonPath& path) {
  if (peek(path) != JsonKind::String) failKind(path, "a string");
  std::string s;
  scanString(&s, path);
  return s;
}

bool JsonReader::boolean(const JsonPath& path) {
  if (peek(path) != JsonKind::Boolean) failKind(path, "true or false");
  const bool value = text_[pos_] == 't';
  pos_ += value ? 4 : 5;
  return value;
}

void JsonReader::enter(const JsonPath& path) {
  if (depth_ >= kMaxDepth) {
    fail(pos_, path, "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
  }
  ++depth_;
  ++pos_;
}

JsonContainer JsonReader::beginObject(const JsonPath& path, std::string_view what) {
  if (peek(path) != JsonKind::Object) failKind(path, what);
  JsonContainer object;
  object.offset = pos_;
  enter(path);
  return object;
}

JsonContainer JsonReader::beginArray(const JsonPath& path, std::string_view what) {
  if (peek(path) != JsonKind::Array) failKind(path, what);
  JsonContainer array;
  array.offset = pos_;
  enter(path);
  return array;
}

bool JsonReader::advance(JsonContainer& container, char close, const JsonPath& path) {
  skipWhitespace();
  const std::size_t n = text_.size();
  const auto closes = [&] {
    if (pos_ >= n || text_[pos_] != close) return false;
    ++pos_;
    --depth_;
    return true;
  };
  if (container.first) {
    container.first = false;
    return !closes();
  }
  const auto closing = [close] { return std::string("'") + close + "'"; };
  if (pos_ >= n) fail(pos_, path, "unexpected end of input; expected ',' or " + closing());
  if (closes()) return false;
  if (text_[pos_] != ',') {
    fail(pos_, path,
         "expected ',' or " + closing() + " after " +
             (close == '}' ? "an object member" : "an array element"));
  }
  ++pos_;
  skipWhitespace();
  if (pos_ < n && text_[pos_] == close) fail(pos_, path, "trailing comma before " + closing());
  return true;
}

bool JsonReader::nextMember(JsonContainer& object, std::string& key, const JsonPath& path) {
  if (!advance(object, '}', path)) return false;
  const std::size_t n = text_.size();
  if (pos_ >= n) fail(pos_, path, "unexpected end of input; expected a key");
  if (text_[pos_] != '"') {
    if (text_[pos_] == '/') fail(pos_, path, "comments are not allowed in JSON");
    fail(pos_, path, "expected a key in double quotes");
  }
  object.keyOffset = pos_;
  key.clear();
  scanString(&key, path);
  skipWhitespace();
  if (pos_ >= n || text_[pos_] != ':') fail(pos_, path.key(key), "expected ':' after the key");
  ++pos_;
  return true;
}

bool JsonReader::nextMember(JsonContainer& object, std::string& key, const JsonPath& path,
                            KeySet& keys) {
  if (!nextMember(object, key, path)) return false;
  if (!keys.insert(key)) fail(object.keyOffset, path.key(key), "duplicate key " + jsonQuote(key));
  return true;
}

bool JsonReader::nextElement(JsonContainer& array, const JsonPath& path) {
  const bool first = array.first;
  if (!advance(array, ']', path)) return false;
  array.index = first ? 0 : array.index + 1;
  return true;
}

namespace {

/// Asks for transparent huge pages on the whole 2 MiB pages inside [p, p + bytes) when that is
/// at least 4 MiB: the array is then faulted in 2 MiB at a time. A 4 KiB page fault costs about
/// 12 µs on the benchmark VM (48 MB: 145 ms in 4 KiB faults, 4 ms in huge pages), more than
/// reading the numbers that fill the page. Only advice: nothing changes where it is refused.
void adviseHugePages(void* p, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  if (bytes < 2 * kHuge) return;
  const auto first = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto last = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

/// Room for more points in `out` (full): doubling while small; from 4096 points on, as many
/// as the rest of the text holds at the bytes per point seen so far, plus 3 % (a 10^6-point
/// ring is then copied once instead of eight times, and its pages faulted in once), at least
/// an eighth more. Beyond what the array holds the capacity stays untouched address space;
/// the caller trims a large excess.
void growPoints(std::vector<glm::dvec2>& out, std::size_t bytesSoFar, std::size_t bytesLeft) {
  const std::size_t n = out.size();
  std::size_t capacity = std::max<std::size_t>(2 * n, 16);
  if (n >= 4096) {
    const double perPoint = std::max(1.0, static_cast<double>(bytesSoFar) / static_cast<double>(n));
    const auto more = static_cast<std::size_t>(static_cast<double>(bytesLeft) / perPoint * 1.03);
    capacity = n + std::max(n / 8, more);
  }
  out.reserve(capacity);
  adviseHugePages(out.data(), out.capacity() * sizeof(glm::dvec2));
}

}  // namespace

void JsonReader::appendPoints(JsonContainer& array, std::vector<glm::dvec2>& out,
                              double maxMagnitude, bool extraNumbers) {
  if (depth_ >= kMaxDepth) return;  // a point would nest too deep: the general path says so
  // A streamed text grows as the loop reads on, but does not move: `begin` stays, `end` moves.
  const char* const begin = text_.data();
  const char* end = begin + text_.size();
  const char* p = begin + pos_;
  bool first = array.first;
  std::size_t index = array.index;
  const auto coordinate = [&](const char* q, double& x) -> const char* {
    q = scanJsonNumber(q, end, x);
    return q && std::abs(x) <= maxMagnitude ? q : nullptr;
  };
  for (;;) {
    // A streamed text: read on here, so that points stay on the fast path (one cut by the end
    // of what has been read would go to the general path, which reads on too).
    if (static_cast<std::size_t>(p - begin) >= refillAt_) {
      pos_ = static_cast<std::size_t>(p - begin);
      refill();
      end = begin + text_.size();
    }
    const char* q = skipSpaces(p, end);
    if (!first) {
      if (q == end || *q != ',') break;
      q = skipSpaces(q + 1, end);
    }
    if (q == end || *q != '[') break;
    glm::dvec2 v;
    q = coordinate(skipSpaces(q + 1, end), v.x);
    if (!q) break;
    q = skipSpaces(q, end);
    if (q == end || *q != ',') break;
    q = coordinate(skipSpaces(q + 1, end), v.y);
    if (!q) break;
    q = skipSpaces(q, end);
    while (extraNumbers && q != end && *q == ',') {
      double ignored = 0.0;  // an altitude and beyond: any number a double holds
      q = scanJsonNumber(skipSpaces(q + 1, end), end, ignored);
      if (!q) break;
      q = skipSpaces(q, end);
    }
    if (!q || q == end || *q != ']') break;
    if (out.size() == out.capacity()) {
      const auto at = static_cast<std::size_t>(q - begin);
      growPoints(out, at - array.offset, std::max(expectedSize(), at) - at);
    }
    out.push_back(v);
    index = first ? 0 : index + 1;
    first = false;
    p = q + 1;
  }
  pos_ = static_cast<std::size_t>(p - begin);
  array.first = first;
  array.index = index;
}

void JsonReader::expectEnd() {
  for (;;) {
    skipWhitespace();
    if (pos_ < text_.size()) fail(pos_, JsonPath(), "unexpected text after the JSON document");
    if (!source_ || source_->done()) return;
    refill();  // whitespace up to what has been read: read on to the end
  }
}

void JsonReader::skipValue(const JsonPath& path, std::vector<JsonMember>* members) {
  switch (peek(path)) {
    case JsonKind::Object: {
      JsonContainer object = beginObject(path);
      KeySet keys;
      std::string key;
      while (nextMember(object, key, path, keys)) {
        const JsonPath child = path.key(key);
        if (members) {
          skipWhitespace();
          members->push_back({key, object.keyOffset, pos_, depth_});
        }
        skipValue(child, nullptr);
      }
      return;
    }
    case JsonKind::Array: {
      JsonContainer array = beginArray(path);
      std::size_t count = 0;
      while (nextElement(array, path)) {
        skipValue(path.index(array.index), nullptr);
        ++count;
      }
      if (count >= 1024) arraySizes_[array.offset] = count;
      return;
    }
    case JsonKind::Number: {
      const JsonNumber number = scanNumber(path);
      // Without an exponent, up to 300 characters can neither overflow nor underflow.
      if (number.exponent || number.text.size() > 300) {
        toDouble(number, path);
      }
      return;
    }
    case JsonKind::String:
      scanString(nullptr, path);
      return;
    case JsonKind::Boolean:
      pos_ += text_[pos_] == 't' ? 4 : 5;
      return;
    case JsonKind::Null:
      pos_ += 4;
      return;
  }
}

void JsonReader::skip(const JsonPath& path) {
  skipValue(path, nullptr);
}

JsonDocument JsonReader::validate() {
  pos_ = 0;
  depth_ = 0;
  const JsonPath root;
  JsonDocument doc;
  doc.kind = peek(root);
  doc.offset = pos_;
  skipValue(root, doc.kind == JsonKind::Object ? &doc.members : nullptr);
  expectEnd();
  validated_ = true;
  return doc;
}

std::vector<JsonMember> JsonReader::members(const JsonPath& path, std::size_t* objectOffset) {
  JsonContainer object = beginObject(path);
  if (objectOffset) *objectOffset = object.offset;
  std::vector<JsonMember> result;
  KeySet keys;
  std::string key;
  while (nextMember(object, key, path, keys)) {
    skipWhitespace();
    result.push_back({key, object.keyOffset, pos_, depth_});
    skipValue(path.key(key), nullptr);
  }
  return result;
}

nlohmann::ordered_json JsonReader::value(const JsonPath& path) {
  using Json = nlohmann::ordered_json;
  switch (peek(path)) {
    case JsonKind::Object: {
      Json j = Json::object();
      auto& members = j.get_ref<Json::object_t&>();
      JsonContainer object = beginObject(path);
      KeySet keys;
      std::string key;
      while (nextMember(object, key, path, keys)) {
        Json member = value(path.key(key));
        // Appended directly: ordered_map's own insertion searches linearly for the key.
        members.emplace_back(key, std::move(member));
      }
      return j;
    }
    case JsonKind::Array: {
      Json j = Json::array();
      auto& elements = j.get_ref<Json::array_t&>();
      JsonContainer array = beginArray(path);
      while (nextElement(array, path)) elements.push_back(value(path.index(array.index)));
      return j;
    }
    case JsonKind::Number: {
      JsonNumber n = scanNumber(path);
      if (n.integer) {
        // Like nlohmann's own parser: non-negative integers unsigned, negative ones signed.
        const char* first = n.text.data();
        const char* last = first + n.text.size();
        if (n.text[0] == '-') {
          std::int64_t v = 0;
          const auto r = std::from_chars(first, last, v);
          if (r.ec == std::errc() && r.ptr == last) return Json(v);
        } else {
          std::uint64_t v = 0;
          const auto r = std::from_chars(first, last, v);
          if (r.ec == std::errc() && r.ptr == last) return Json(v);
        }
      }
      return Json(toDouble(n, path));
    }
    case JsonKind::String: {
      std::string s;
      scanString(&s, path);
      return Json(std::move(s));
    }
    case JsonKind::Boolean:
      return Json(boolean(path));
    case JsonKind::Null:
      pos_ += 4;
      return Json(nullptr);
  }
  return Json();
}

void appendQuoted(std::string& out, std::string_view s) {
  out += '"';
  std::size_t segment = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c != '"' && c != '\\') continue;
    out.append(s.substr(segment, i - segment));
    segment = i + 1;
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default: {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
        out += buf;
      }
    }
  }
  out.append(s.substr(segment));
  out += '"';
}

std::string jsonQuote(std::string_view s) {
  std::string out;
  appendQuoted(out, s);
  return out;
}

void appendNumber(std::string& out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

bool isValidUtf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  std::size_t i = 0;
  while (i < s.size()) {
    if (p[i] < 0x80) {
      ++i;
      continue;
    }
    const std::size_t length = utf8Sequence(p + i, s.size() - i, nullptr);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

}  // namespace roadloop::scene::detail
