// RIFF/WAVE PCM encoding and atomic WAV files.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "compiler/io/atomic_write.h"
#include "compiler/speech/speech.h"

namespace mien {
namespace {

void Put16(std::string& out, uint32_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
}
void Put32(std::string& out, uint32_t v) {
  Put16(out, v & 0xFFFF);
  Put16(out, v >> 16);
}

// An output file gets the usual 0666 less the umask.
mode_t OutputFileMode() {
  mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

}  // namespace

std::string EncodeWav(const std::vector<int16_t>& samples, int sample_rate) {
  const uint32_t data_bytes = static_cast<uint32_t>(samples.size() * 2);
  std::string out;
  out.reserve(44 + data_bytes);
  out += "RIFF";
  Put32(out, 36 + data_bytes);  // Everything after this field.
  out += "WAVE";
  out += "fmt ";
  Put32(out, 16);  // PCM fmt chunk size.
  Put16(out, 1);   // PCM.
  Put16(out, 1);   // Mono.
  Put32(out, static_cast<uint32_t>(sample_rate));
  Put32(out, static_cast<uint32_t>(sample_rate) * 2);  // Bytes per second.
  Put16(out, 2);                                       // Bytes per frame.
  Put16(out, 16);                                      // Bits per sample.
  out += "data";
  Put32(out, data_bytes);
  for (int16_t s : samples) Put16(out, static_cast<uint16_t>(s));
  return out;
}

bool WriteWav(const std::string& path, const std::vector<int16_t>& samples, int sample_rate, std::string& error) {
  StagedWav staged;
  return staged.Stage(path, samples, sample_rate, error) && staged.Commit(error);
}

StagedWav::~StagedWav() {
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

bool StagedWav::Stage(const std::string& path, const std::vector<int16_t>& samples, int sample_rate, std::string& error) {
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  // A RIFF chunk size is 32 bits: about 27 hours of 22 kHz speech.
  if (samples.size() > (0xFFFFFFFFu - 36) / 2) {
    error = "cannot write " + path + ": the speech is too long for a WAV file";
    return false;
  }
  path_ = path;
  return WriteTempBeside(path, EncodeWav(samples, sample_rate), OutputFileMode(), temp_, error);
}

bool StagedWav::Commit(std::string& error) {
  if (temp_.empty()) {
    error = "cannot write " + path_ + ": nothing was staged";
    return false;
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    error = std::string("cannot write ") + path_ + ": " + std::strerror(errno);
    ::unlink(temp_.c_str());
    temp_.clear();
    return false;
  }
  temp_.clear();
  return true;
}

}  // namespace mien
