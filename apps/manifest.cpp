#include "apps/manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace fs = std::filesystem;

namespace fourd::apps {

std::string file_checksum(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(fmt::format("{}: cannot read the file to check it", path));
  std::uint64_t h = 1469598103934665603ULL;
  const std::uint64_t prime = 1099511628211ULL;
  std::vector<char> buf(1 << 20);
  while (f) {
    f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::size_t n = static_cast<std::size_t>(f.gcount());
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, buf.data() + i, 8);
      h = (h ^ w) * prime;
    }
    for (; i < n; ++i) h = (h ^ static_cast<unsigned char>(buf[i])) * prime;
  }
  return fmt::format("{:016x}", h);
}

std::string manifest_path(const std::string& dir, const std::string& stage) {
  return (fs::path(dir) / ".fourd" / (stage + ".manifest")).string();
}

std::optional<Manifest> read_manifest(const std::string& dir, const std::string& stage) {
  std::ifstream f(manifest_path(dir, stage));
  if (!f) return std::nullopt;
  std::string magic, version;
  Manifest m;
  if (!(f >> magic >> version >> m.input_hash) || magic != "fourd-manifest" || version != "v1") return std::nullopt;
  ManifestEntry e;
  while (f >> e.size >> e.checksum) {
    std::getline(f >> std::ws, e.name);
    if (e.name.empty()) return std::nullopt;
    m.files.push_back(e);
  }
  if (!f.eof()) return std::nullopt;
  return m;
}

void write_manifest(const std::string& dir, const std::string& stage, const std::string& input_hash,
                    const std::vector<std::string>& names) {
  const fs::path path = manifest_path(dir, stage);
  fs::create_directories(path.parent_path());
  std::ostringstream text;
  text << "fourd-manifest v1 " << input_hash << "\n";
  for (const std::string& n : names) {
    const std::string file = (fs::path(dir) / n).string();
    if (!fs::is_regular_file(file))
      throw InputError(fmt::format("{}: the {} stage did not write {} (report this scene)", dir, stage, n));
    text << fs::file_size(file) << " " << file_checksum(file) << " " << n << "\n";
  }
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text.str();
    if (!out) throw InputError(fmt::format("{}: cannot write the stage manifest", tmp.string()));
  }
  fs::rename(tmp, path);
}

void restrict_manifest(const std::string& dir, const std::string& stage, const std::vector<std::string>& names) {
  const std::optional<Manifest> m = read_manifest(dir, stage);
  if (!m) return;
  std::ostringstream text;
  text << "fourd-manifest v1 " << m->input_hash << "\n";
  for (const ManifestEntry& e : m->files)
    if (std::find(names.begin(), names.end(), e.name) != names.end()) text << e.size << " " << e.checksum << " " << e.name << "\n";
  const fs::path path = manifest_path(dir, stage), tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text.str();
    if (!out) throw InputError(fmt::format("{}: cannot write the stage manifest", tmp.string()));
  }
  fs::rename(tmp, path);
}

void remove_manifest(const std::string& dir, const std::string& stage) {
  std::error_code ec;
  fs::remove(manifest_path(dir, stage), ec);
}

std::string reuse_problem(const std::string& dir, const std::string& stage, const std::string& input_hash,
                          const std::vector<std::string>& required) {
  const std::optional<Manifest> m = read_manifest(dir, stage);
  if (!m) {
    bool any = false;
    for (const auto& n : required) any = any || fs::exists(fs::path(dir) / n);
    return any ? "no manifest of the previous output (a run stopped in this stage, or older output)"
               : "no previous output";
  }
  if (m->input_hash != input_hash) return fmt::format("inputs changed (hash {} -> {})", m->input_hash, input_hash);
  for (const auto& n : required)
    if (std::none_of(m->files.begin(), m->files.end(), [&](const ManifestEntry& e) { return e.name == n; }))
      return fmt::format("{} was not produced by the previous run", n);
  for (const ManifestEntry& e : m->files) {
    const fs::path p = fs::path(dir) / e.name;
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(p, ec);
    if (ec) return fmt::format("{} is missing", e.name);
    if (size != e.size) return fmt::format("{} changed size ({} -> {} bytes)", e.name, e.size, size);
    std::string sum;
    try {
      sum = file_checksum(p.string());
    } catch (const InputError&) {
      return fmt::format("{} is unreadable", e.name);
    }
    if (sum != e.checksum) return fmt::format("{} changed (checksum {} -> {})", e.name, e.checksum, sum);
  }
  return "";
}

}  // namespace fourd::apps
