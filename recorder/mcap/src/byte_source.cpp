#include "byte_source.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ntvarm::mcap::detail {

Bytes ByteSource::read(std::uint64_t offset, std::uint64_t n) const {
  if (offset > size() || n > size() - offset) {
    throw std::logic_error("mcap reader: internal read of " + std::to_string(n) + " bytes at " +
                           std::to_string(offset) + " past the end of the file");
  }
  Bytes out(static_cast<std::size_t>(n));
  if (n > 0) read(offset, static_cast<std::size_t>(n), out.data());
  return out;
}

namespace {

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("mcap reader: cannot open " + path + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw std::runtime_error("mcap reader: " + path + " is not a regular file");
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~FileSource() override { ::close(fd_); }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;

  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    // Record prefixes and small records come through a read-ahead window: one pread per 64 KiB, not per
    // field.
    if (n <= kWindow / 4) {
      if (offset < window_offset_ || offset + n > window_offset_ + window_.size()) {
        window_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(kWindow, size_ - offset)));
        pread_all(offset, window_.size(), window_.data());
        window_offset_ = offset;
      }
      std::memcpy(out, window_.data() + (offset - window_offset_), n);
      return;
    }
    pread_all(offset, n, out);
  }

 private:
  static constexpr std::uint64_t kWindow = 64 * 1024;

  void pread_all(std::uint64_t offset, std::size_t n, std::uint8_t* out) const {
    while (n > 0) {
      const ssize_t r = ::pread(fd_, out, n, static_cast<off_t>(offset));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) {
        throw std::runtime_error("mcap reader: read of " + path_ + " at offset " + std::to_string(offset) +
                                 " failed: " + (r < 0 ? std::strerror(errno) : "file shrank while reading"));
      }
      out += r;
      n -= static_cast<std::size_t>(r);
      offset += static_cast<std::uint64_t>(r);
    }
  }

  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  mutable Bytes window_;
  mutable std::uint64_t window_offset_ = 0;
};

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::span<const std::uint8_t> bytes) : bytes_(bytes.begin(), bytes.end()) {}
  std::uint64_t size() const override { return bytes_.size(); }
  void read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    std::memcpy(out, bytes_.data() + offset, n);
  }

 private:
  Bytes bytes_;
};

}  // namespace

std::unique_ptr<ByteSource> open_file_source(const std::string& path) {
  return std::make_unique<FileSource>(path);
}

std::unique_ptr<ByteSource> make_memory_source(std::span<const std::uint8_t> bytes) {
  return std::make_unique<MemorySource>(bytes);
}

}  // namespace ntvarm::mcap::detail
