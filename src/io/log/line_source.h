// LineSource: text lines from a plain or gzip-compressed file.
//
// The compression is detected from the file's magic bytes, not its name.
// A truncated or corrupt gzip stream is not an exception: the lines read so far
// stay valid, next() returns false, and error() says what went wrong and where.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace rbpf {

class LineSource {
 public:
  // Throws std::runtime_error("cannot open PATH: reason") if the file cannot be opened.
  explicit LineSource(const std::string& path);
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;

  // No line of a valid log comes near this (a scan of 10^6 readings and as
  // many remissions is ~20 MB); a longer one is not held in memory.
  static constexpr size_t kMaxLineBytes = size_t{32} << 20;

  // Reads the next line without its line terminator ("\n" or "\r\n").
  // Returns false at the end of the input (or when the stream broke, see error()).
  // A line longer than kMaxLineBytes is consumed but not kept: `line` is
  // empty and last_line_too_long() is true.
  bool next(std::string& line);
  bool last_line_too_long() const;

  size_t line_number() const;      // 1-based number of the line last returned
  double progress() const;         // fraction of the file's bytes consumed, 0..1
  const std::string& error() const;  // empty unless the input ended abnormally
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rbpf
