#include "studies/specimen_cache.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>

namespace fracmap::study {

namespace {

std::atomic<std::uint64_t> g_temp_counter{0};

// Part of the temporary file name: the cache folder may be shared by tasks
// on several hosts (a SLURM array), where process ids repeat.
std::string host_tag() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "host";
  return buf;
}

}  // namespace

SpecimenCache::SpecimenCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::filesystem::path SpecimenCache::dir_for_database(const std::filesystem::path& db_path) {
  std::filesystem::path p = db_path;
  p += ".cache";
  return p / "specimens";
}

std::filesystem::path SpecimenCache::file_for(const std::string& key) const {
  return dir_ / (key + ".bin");
}

std::shared_ptr<const engine::Specimen> SpecimenCache::get(const engine::Material& material,
                                                           const engine::SpecimenSpec& spec,
                                                           int threads) {
  const std::string key = engine::specimen_key(material, spec);
  std::shared_ptr<Entry> entry;
  {
    std::unique_lock lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      entry = it->second;
      // Another caller is producing it (or has): wait for that one.
      ready_.wait(lock, [&] { return entry->ready; });
      if (entry->error.empty()) {
        ++stats_.memory_hits;
        return entry->value;
      }
      throw std::runtime_error(entry->error);
    }
    entry = std::make_shared<Entry>();
    entries_.emplace(key, entry);
  }
  // This caller produces the specimen; the others wait on `ready_`.
  std::shared_ptr<const engine::Specimen> value;
  std::string error;
  bool generated = false;
  try {
    if (!dir_.empty()) value = load_file(key);
    if (!value) {
      engine::GenesisOptions options;
      options.threads = threads;
      auto made = std::make_shared<engine::Specimen>(engine::make_specimen(material, spec, options));
      generated = true;
      if (!dir_.empty()) {
        // A specimen that cannot be cached is still good for this run.
        try {
          store_file(key, *made);
        } catch (const std::exception&) {
          std::lock_guard lock(mutex_);
          ++stats_.write_errors;
        }
      }
      value = std::move(made);
    }
  } catch (const std::exception& e) {
    error = fmt::format("specimen {}: {}", key, e.what());
  }
  {
    std::lock_guard lock(mutex_);
    entry->ready = true;
    if (error.empty()) {
      entry->value = value;
      if (generated) {
        ++stats_.generated;
      } else {
        ++stats_.loaded;
      }
    } else {
      entry->error = error;
      entries_.erase(key);  // the next call tries again
    }
  }
  ready_.notify_all();
  if (!error.empty()) throw std::runtime_error(error);
  return value;
}

void SpecimenCache::forget(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it != entries_.end() && it->second->ready) entries_.erase(it);
}

SpecimenCacheStats SpecimenCache::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::shared_ptr<const engine::Specimen> SpecimenCache::load_file(const std::string& key) {
  const std::filesystem::path file = file_for(key);
  std::ifstream in(file, std::ios::binary);
  if (!in) return nullptr;  // absent
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  auto s = std::make_shared<engine::Specimen>();
  std::string error;
  const bool ok = !in.bad() && engine::from_bytes(bytes, *s, error) &&
                  engine::specimen_key(s->material, s->spec) == key;
  if (!ok) {
    std::lock_guard lock(mutex_);
    ++stats_.corrupt;
    return nullptr;
  }
  return s;
}

void SpecimenCache::store_file(const std::string& key, const engine::Specimen& s) const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", dir_.string(), ec.message()));
  const std::vector<std::uint8_t> bytes = engine::to_bytes(s);
  const std::filesystem::path final_path = file_for(key);
  std::filesystem::path temp = final_path;
  temp += fmt::format(".tmp.{}.{}.{}", host_tag(), ::getpid(), g_temp_counter.fetch_add(1));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(temp, ec);
      throw std::runtime_error(fmt::format("cannot write {}", temp.string()));
    }
  }
  // Readers see the old file or the whole new one, never a partial write.
  std::filesystem::rename(temp, final_path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(fmt::format("cannot rename to {}: {}", final_path.string(), why));
  }
}

}  // namespace fracmap::study
