// LineSource on zlib's gz* API: gzread inflates gzip input and passes any
// other file through unchanged ("transparent" mode), so one code path serves
// both. Compression is recognised by zlib from the magic bytes 1f 8b.
#include "io/log/line_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace rbpf {

namespace {
constexpr size_t kChunkBytes = 256 * 1024;  // decompressed bytes per gzread
}  // namespace

struct LineSource::Impl {
  std::string path;
  gzFile file = nullptr;
  double file_bytes = 0.0;   // size of the file on disk (compressed size for .gz)
  bool compressed = false;   // file starts with the gzip magic 1f 8b
  std::vector<char> buffer;  // decompressed data not yet handed out
  size_t pos = 0;            // next unread byte in buffer
  size_t end = 0;            // one past the last valid byte in buffer
  bool eof = false;          // no more data will come from the file
  double bytes_out = 0.0;    // bytes gzread has returned so far
  mutable double last_progress = 0.0;  // progress() never goes back
  size_t line_number = 0;
  bool too_long = false;     // the line last returned exceeded kMaxLineBytes
  std::string error;

  // Appends to `line` unless that passes the cap; then drops it and the rest.
  void keep(std::string& line, const char* begin, size_t len) {
    if (too_long) return;
    if (line.size() + len > kMaxLineBytes) {
      too_long = true;
      std::string().swap(line);
      return;
    }
    line.append(begin, len);
  }

  // A stream break seen by fill(), turned into `error` once the bytes decoded
  // before it have been handed out (only then is the line count known).
  std::string break_what, break_detail;

  // Refills the buffer; returns false when no new bytes came (end or error).
  bool fill();
};

bool LineSource::Impl::fill() {
  pos = 0;
  end = 0;
  if (eof) return false;
  errno = 0;
  const int got = gzread(file, buffer.data(), static_cast<unsigned>(buffer.size()));
  const int read_errno = errno;  // meaningful when zlib reports Z_ERRNO
  int errnum = Z_OK;
  const char* msg = gzerror(file, &errnum);
  const bool broken = got < 0 || (errnum != Z_OK && errnum != Z_STREAM_END);
  if (got > 0) {
    end = static_cast<size_t>(got);
    bytes_out += static_cast<double>(got);
  }
  if (broken) {
    // Z_BUF_ERROR is zlib's "unexpected end of file": the stream was cut short.
    // Bytes decoded before the break (got > 0) are still handed out.
    const char* what = errnum == Z_BUF_ERROR ? "gzip stream truncated"
                       : errnum == Z_ERRNO   ? "read error"
                                             : "gzip stream corrupt";
    break_what = what;
    break_detail = errnum == Z_ERRNO ? std::strerror(read_errno) : (msg && *msg ? msg : "unknown");
    // zlib prefixes its message with the file's name, "<fd:N>: " after gzdopen.
    const size_t colon = break_detail.find(": ");
    if (break_detail.rfind("<fd:", 0) == 0 && colon != std::string::npos) break_detail.erase(0, colon + 2);
    eof = true;
  } else if (got == 0) {
    eof = true;
  }
  return end > 0;
}

LineSource::LineSource(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    const int err = S_ISDIR(st.st_mode) ? EISDIR : errno;
    ::close(fd);
    throw std::runtime_error("cannot open " + path + ": " + std::strerror(err));
  }
  impl_->file_bytes = static_cast<double>(st.st_size);
  unsigned char magic[2] = {0, 0};
  impl_->compressed = ::pread(fd, magic, 2, 0) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  impl_->file = gzdopen(fd, "rb");
  if (!impl_->file) {
    ::close(fd);
    throw std::runtime_error("cannot open " + path + ": out of memory");
  }
  gzbuffer(impl_->file, kChunkBytes);
  impl_->buffer.resize(kChunkBytes);
}

LineSource::~LineSource() {
  if (impl_ && impl_->file) gzclose(impl_->file);
}

bool LineSource::next(std::string& line) {
  Impl& s = *impl_;
  line.clear();
  s.too_long = false;
  bool any = false;  // whether bytes of this line were consumed before the end
  for (;;) {
    if (s.pos == s.end && !s.fill()) {
      // End of input. A final line without '\n' still counts, unless the
      // stream broke: then its tail is missing and it must not be delivered.
      if (!s.break_what.empty() && s.error.empty()) {
        s.error = s.path + ": " + s.break_what + " after line " + std::to_string(s.line_number) +
                  " (" + s.break_detail + ")";
      }
      if (!any || !s.error.empty()) {
        line.clear();
        return false;
      }
      break;
    }
    const char* begin = s.buffer.data() + s.pos;
    const size_t avail = s.end - s.pos;
    const void* nl = std::memchr(begin, '\n', avail);
    if (nl) {
      const size_t len = static_cast<size_t>(static_cast<const char*>(nl) - begin);
      s.keep(line, begin, len);
      s.pos += len + 1;
      break;
    }
    s.keep(line, begin, avail);
    s.pos = s.end;
    any = true;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++s.line_number;
  return true;
}

size_t LineSource::line_number() const { return impl_->line_number; }

bool LineSource::last_line_too_long() const { return impl_->too_long; }

double LineSource::progress() const {
  const Impl& s = *impl_;
  if ((s.eof && s.pos == s.end) || s.file_bytes <= 0.0) return 1.0;
  // Plain files pass through 1:1, so the bytes handed out are exact. For
  // gzip, gzoffset is the position in the compressed file (less the input
  // zlib holds but has not inflated yet); it runs a little ahead of the lines.
  const double consumed = s.compressed ? static_cast<double>(gzoffset(s.file))
                                       : s.bytes_out - static_cast<double>(s.end - s.pos);
  const double f = consumed / s.file_bytes;
  s.last_progress = std::max(s.last_progress, std::min(f, 1.0));  // never goes back
  return s.last_progress;
}

const std::string& LineSource::error() const { return impl_->error; }
const std::string& LineSource::path() const { return impl_->path; }

}  // namespace rbpf
