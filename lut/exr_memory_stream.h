// SPDX-License-Identifier: Apache-2.0
// OpenEXR streams over memory, for writers and readers that keep OpenEXR's own file handling away
// from the file system: a file is encoded into a MemoryOStream and then written by
// media::io::write_file_atomic (whose writes report every failure; OpenEXR's destructors swallow
// late write errors), and decoded from bytes read by media::io::read_file (bounded).
#ifndef POLYVOL_LUT_EXR_MEMORY_STREAM_H
#define POLYVOL_LUT_EXR_MEMORY_STREAM_H

#include <Iex.h>
#include <ImfIO.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace media::exr {

class MemoryOStream final : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("(memory)") {}
  void write(const char c[], int n) override {
    if (n < 0) throw Iex::ArgExc("negative write size");
    const std::size_t end = pos_ + std::size_t(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(bytes_.data() + pos_, c, std::size_t(n));
    pos_ = end;
  }
  std::uint64_t tellp() override { return pos_; }
  void seekp(std::uint64_t pos) override { pos_ = std::size_t(pos); }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
  std::size_t pos_ = 0;
};

class MemoryIStream final : public Imf::IStream {
 public:
  MemoryIStream(const std::string& name, std::string_view bytes) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    const std::uint64_t size = bytes_.size();
    if (n < 0 || pos_ > size || std::uint64_t(n) > size - pos_) throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, std::size_t(n));
    pos_ += std::uint64_t(n);
    return pos_ < size;
  }
  std::uint64_t tellg() override { return pos_; }
  void seekg(std::uint64_t pos) override { pos_ = pos; }  // past the end is allowed; reads then throw

 private:
  std::string_view bytes_;
  std::uint64_t pos_ = 0;
};

}  // namespace media::exr

#endif  // POLYVOL_LUT_EXR_MEMORY_STREAM_H
