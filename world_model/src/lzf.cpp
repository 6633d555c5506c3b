#include "lzf.h"

#include <cstring>

namespace octoclear::world_model::detail {

namespace {
constexpr std::size_t kMaxLiteral = 32;       // a literal run holds 1..32 bytes
constexpr std::size_t kMaxOffset = 1 << 13;   // back references reach 8192 bytes
constexpr std::size_t kMaxMatch = 255 + 7 + 2; // longest back reference
constexpr unsigned kHashBits = 14;

inline std::uint32_t hash3(const std::uint8_t* p) {
  const std::uint32_t v = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}
}  // namespace

bool lzfDecompress(const std::uint8_t* in, std::size_t in_size, std::vector<std::uint8_t>& out,
                   std::size_t expected_size) {
  out.assign(expected_size, 0);
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (ip + len > in_size || op + len > expected_size) return false;
      std::memcpy(out.data() + op, in + ip, len);
      ip += len;
      op += len;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) return false;
        len += in[ip++];
      }
      len += 2;
      if (ip >= in_size) return false;
      const std::size_t back = ((std::size_t(ctrl) & 0x1f) << 8) + in[ip++] + 1;
      if (back > op || op + len > expected_size) return false;
      std::size_t ref = op - back;
      for (std::size_t i = 0; i < len; ++i) out[op++] = out[ref++];  // may overlap
    }
  }
  return op == expected_size;
}

std::vector<std::uint8_t> lzfCompress(const std::uint8_t* in, std::size_t in_size) {
  std::vector<std::uint8_t> out;
  out.reserve(in_size / 2 + 64);
  std::vector<std::int64_t> table(std::size_t(1) << kHashBits, -1);
  std::size_t literal_start = 0;  // first byte of the pending literal run
  std::size_t ip = 0;

  auto flushLiterals = [&](std::size_t end) {
    while (literal_start < end) {
      const std::size_t n = std::min(kMaxLiteral, end - literal_start);
      out.push_back(static_cast<std::uint8_t>(n - 1));
      out.insert(out.end(), in + literal_start, in + literal_start + n);
      literal_start += n;
    }
  };

  while (ip + 2 < in_size) {
    const std::uint32_t h = hash3(in + ip);
    const std::int64_t cand = table[h];
    table[h] = static_cast<std::int64_t>(ip);
    if (cand >= 0 && ip - static_cast<std::size_t>(cand) <= kMaxOffset &&
        in[cand] == in[ip] && in[cand + 1] == in[ip + 1] && in[cand + 2] == in[ip + 2]) {
      const std::size_t ref = static_cast<std::size_t>(cand);
      std::size_t len = 3;
      const std::size_t max_len = std::min(kMaxMatch, in_size - ip);
      while (len < max_len && in[ref + len] == in[ip + len]) ++len;
      flushLiterals(ip);
      const std::size_t back = ip - ref - 1;
      const std::size_t code_len = len - 2;
      if (code_len < 7) {
        out.push_back(static_cast<std::uint8_t>((code_len << 5) | (back >> 8)));
      } else {
        out.push_back(static_cast<std::uint8_t>((7 << 5) | (back >> 8)));
        out.push_back(static_cast<std::uint8_t>(code_len - 7));
      }
      out.push_back(static_cast<std::uint8_t>(back & 0xff));
      // Index a few positions inside the match so later data can refer to it.
      const std::size_t end = ip + len;
      for (std::size_t k = ip + 1; k + 2 < in_size && k < end; ++k) table[hash3(in + k)] = static_cast<std::int64_t>(k);
      ip = end;
      literal_start = ip;
    } else {
      ++ip;
    }
  }
  flushLiterals(in_size);
  return out;
}

}  // namespace octoclear::world_model::detail
