// SPDX-License-Identifier: Apache-2.0
#include "output_set.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

#include "atomic_write.h"

namespace media::io {

namespace fs = std::filesystem;

namespace {

Error cannot_write(const std::string& what, const std::string& why) {
  return Error{ErrorCode::io_write, "cannot write " + what + ": " + why};
}

// A plain file name: no folder part, not "." or "..".
bool plain_name(const std::string& s) { return !s.empty() && s != "." && s != ".." && s.find('/') == std::string::npos; }

// The files the previous set's manifest lists (empty when there is none or it cannot be read:
// then only the files the new set replaces are replaced).
std::vector<std::string> previous_files(const fs::path& manifest) {
  std::vector<std::string> names;
  auto text = read_file(manifest.string(), std::uint64_t(1) << 24, "an output set's manifest");
  if (!text) return names;
  const nlohmann::json j = nlohmann::json::parse(text.value(), nullptr, false);
  if (!j.is_object() || !j.contains("files") || !j["files"].is_array()) return names;
  for (const auto& f : j["files"]) {
    if (f.is_string() && plain_name(f.get<std::string>())) names.push_back(f.get<std::string>());
  }
  return names;
}

}  // namespace

OutputSet::OutputSet(std::string dir, std::string staging, std::string manifest, bool in_place)
    : dir_(std::move(dir)), staging_(std::move(staging)), manifest_(std::move(manifest)), in_place_(in_place) {}

OutputSet::OutputSet(OutputSet&& other) noexcept
    : dir_(std::move(other.dir_)),
      staging_(std::move(other.staging_)),
      manifest_(std::move(other.manifest_)),
      in_place_(other.in_place_),
      done_(other.done_) {
  other.done_ = true;
}

OutputSet::~OutputSet() {
  if (done_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

Result<OutputSet> OutputSet::create(const std::string& dir, std::string manifest) {
  if (dir.empty()) return cannot_write("''", std::strerror(ENOENT));
  if (!plain_name(manifest)) return Error{ErrorCode::invalid_data, "output set: bad manifest name '" + manifest + "'"};
  std::error_code ec;
  // Links resolved: the staging folder must be on the target's file system, beside or in it.
  const fs::path p = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (ec) return cannot_write(dir, ec.message());
  const fs::file_status st = fs::status(p, ec);
  const bool in_place = fs::exists(st);
  if (in_place && !fs::is_directory(st)) return cannot_write(dir, "it exists and is not a directory");
  if (!in_place) {
    fs::create_directories(p.parent_path(), ec);
    if (ec) return cannot_write(dir, "cannot create its folder: " + ec.message());
  }
  // Staging folders of killed runs: beside the folder (a run into a new folder) and inside it.
  remove_stale_temporaries(p.string());
  if (in_place) remove_stale_temporaries((p / manifest).string());
  const std::string staging = temporary_path_for(in_place ? (p / manifest).string() : p.string());
  if (!fs::create_directory(staging, ec) || ec) {
    return cannot_write(dir, ec ? ec.message() : std::string("its staging folder already exists"));
  }
  return OutputSet(p.string(), staging, std::move(manifest), in_place);
}

std::string OutputSet::path(const std::string& name) const { return (fs::path(staging_) / name).string(); }

Result<void> OutputSet::commit() {
  if (done_) return Error{ErrorCode::invalid_data, "output set for " + dir_ + ": already committed"};
  if (!in_place_) {
    if (std::rename(staging_.c_str(), dir_.c_str()) == 0) {
      done_ = true;
      return {};
    }
    // Someone made the folder meanwhile: move the files in one by one instead.
    if (errno != EEXIST && errno != ENOTEMPTY) return cannot_write(dir_, std::strerror(errno));
  }
  return commit_in_place();
}

Result<void> OutputSet::commit_in_place() {
  const fs::path dir(dir_), staging(staging_);
  std::set<std::string> staged;
  std::error_code ec;
  for (fs::directory_iterator it(staging, ec), end; !ec && it != end; it.increment(ec)) {
    staged.insert(it->path().filename().string());
  }
  if (ec) return cannot_write(dir_, ec.message());
  // 1. The previous manifest goes first: from here until step 4 the folder claims no set.
  const std::vector<std::string> previous = previous_files(dir / manifest_);
  if (::unlink((dir / manifest_).c_str()) != 0 && errno != ENOENT) {
    return cannot_write((dir / manifest_).string(), std::strerror(errno));
  }
  // 2. The previous set's files that this one does not replace (plain files only).
  for (const std::string& name : previous) {
    if (name == manifest_ || staged.count(name)) continue;
    if (fs::is_regular_file(fs::symlink_status(dir / name, ec))) fs::remove(dir / name, ec);
  }
  // 3. The new files, then 4. the manifest, each by one rename.
  auto move_in = [&](const std::string& name) -> Result<void> {
    if (std::rename((staging / name).c_str(), (dir / name).c_str()) != 0) {
      return cannot_write((dir / name).string(), std::strerror(errno));
    }
    return {};
  };
  for (const std::string& name : staged) {
    if (name == manifest_) continue;
    if (auto r = move_in(name); !r) return r;
  }
  if (staged.count(manifest_)) {
    if (auto r = move_in(manifest_); !r) return r;
  }
  fs::remove_all(staging, ec);
  done_ = true;
  return {};
}

}  // namespace media::io
