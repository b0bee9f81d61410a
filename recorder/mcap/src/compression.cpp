#include "ntvarm/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace ntvarm::mcap {

std::string_view compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      break;
  }
  return "";
}

std::optional<Compression> parse_compression(std::string_view name) {
  if (name.empty()) return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return std::nullopt;
}

namespace {

Bytes zstd_compress(ZSTD_CCtx* ctx, std::span<const std::uint8_t> in, int level) {
  Bytes out(ZSTD_compressBound(in.size()));
  const std::size_t n = ZSTD_compressCCtx(ctx, out.data(), out.size(), in.data(), in.size(),
                                          level == 0 ? ZSTD_CLEVEL_DEFAULT : level);
  if (ZSTD_isError(n))
    throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

Bytes zstd_decompress(std::span<const std::uint8_t> in, std::uint64_t size) {
  const unsigned long long declared = ZSTD_getFrameContentSize(in.data(), in.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR) throw std::runtime_error("zstd: input is not a zstd frame");
  if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != size) {
    throw std::runtime_error("zstd: frame declares " + std::to_string(declared) +
                             " bytes but the chunk declares " + std::to_string(size));
  }
  Bytes out(static_cast<std::size_t>(size));
  std::uint8_t dummy = 0;
  const std::size_t n = ZSTD_decompress(size ? out.data() : &dummy, out.size(), in.data(), in.size());
  if (ZSTD_isError(n))
    throw std::runtime_error(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n));
  if (n != size) {
    throw std::runtime_error("zstd: decompressed " + std::to_string(n) + " bytes, the chunk declares " +
                             std::to_string(size));
  }
  return out;
}

Bytes lz4_compress(std::span<const std::uint8_t> in, int level) {
  LZ4F_preferences_t prefs{};
  prefs.compressionLevel = level;
  Bytes out(LZ4F_compressFrameBound(in.size(), &prefs));
  const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
  if (LZ4F_isError(n))
    throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

Bytes lz4_decompress(std::span<const std::uint8_t> in, std::uint64_t size) {
  LZ4F_dctx* raw = nullptr;
  const std::size_t rc = LZ4F_createDecompressionContext(&raw, LZ4F_VERSION);
  if (LZ4F_isError(rc)) throw std::runtime_error("lz4: cannot create a decompression context");
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw,
                                                                           &LZ4F_freeDecompressionContext);

  Bytes out(static_cast<std::size_t>(size));
  std::uint8_t dummy = 0;
  std::size_t in_pos = 0, out_pos = 0, hint = 1;
  while (in_pos < in.size()) {
    std::size_t src_size = in.size() - in_pos;
    std::size_t dst_size = out.size() - out_pos;
    hint = LZ4F_decompress(ctx.get(), dst_size ? out.data() + out_pos : &dummy, &dst_size, in.data() + in_pos,
                           &src_size, nullptr);
    if (LZ4F_isError(hint)) {
      throw std::runtime_error(std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint));
    }
    if (src_size == 0 && dst_size == 0) {
      throw std::runtime_error("lz4: data decompresses to more than the " + std::to_string(size) +
                               " bytes the chunk declares");
    }
    in_pos += src_size;
    out_pos += dst_size;
  }
  if (hint != 0) throw std::runtime_error("lz4: frame is truncated");
  if (out_pos != size) {
    throw std::runtime_error("lz4: decompressed " + std::to_string(out_pos) + " bytes, the chunk declares " +
                             std::to_string(size));
  }
  return out;
}

}  // namespace

Bytes compress(Compression c, std::span<const std::uint8_t> input, int level) {
  return Compressor(c, level).compress(input);
}

Compressor::Compressor(Compression c, int level) : compression_(c), level_(level) {
  if (c == Compression::kZstd) {
    zstd_ = ZSTD_createCCtx();
    if (!zstd_) throw std::runtime_error("zstd: cannot create a compression context");
  }
}

Compressor::~Compressor() { ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_)); }

Bytes Compressor::compress(std::span<const std::uint8_t> input) {
  switch (compression_) {
    case Compression::kZstd:
      return zstd_compress(static_cast<ZSTD_CCtx*>(zstd_), input, level_);
    case Compression::kLz4:
      return lz4_compress(input, level_);
    case Compression::kNone:
      break;
  }
  return Bytes(input.begin(), input.end());
}

Bytes decompress(Compression c, std::span<const std::uint8_t> input, std::uint64_t uncompressed_size) {
  switch (c) {
    case Compression::kZstd:
      return zstd_decompress(input, uncompressed_size);
    case Compression::kLz4:
      return lz4_decompress(input, uncompressed_size);
    case Compression::kNone:
      break;
  }
  if (input.size() != uncompressed_size) {
    throw std::runtime_error("uncompressed chunk holds " + std::to_string(input.size()) +
                             " bytes but declares " + std::to_string(uncompressed_size));
  }
  return Bytes(input.begin(), input.end());
}

}  // namespace ntvarm::mcap
