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

  // Reads the next line without its line terminator ("\n" or "\r\n").
  // Returns false at the end of the input (or when the stream broke, see error()).
  bool next(std::string& line);

  size_t line_number() const;      // 1-based number of the line last returned
  double progress() const;         // fraction of the file's bytes consumed, 0..1
  const std::string& error() const;  // empty unless the input ended abnormally
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rbpf
