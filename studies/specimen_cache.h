#pragma once
// Consolidated specimens shared by many runs, generated once.
//
// A specimen depends only on (material, spec) (engine/genesis.h), so it is
// keyed by engine::specimen_key(material, spec). get() looks in memory, then
// in `<dir>/<key>.bin` (engine::to_bytes), and only then runs genesis, which
// writes the file atomically (temporary file in the same folder, named by
// host, process and counter, + rename): processes on several hosts sharing
// the folder (SLURM tasks) may generate the same specimen at once, and each
// reader sees no file or a whole one.
// A file that does not decode, or decodes to another key, is regenerated.
// Concurrent get() calls for the same key wait for a single genesis.
//
// Thread-safe. Genesis runs on the calling thread (inside its task_arena).
#include <condition_variable>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "engine/genesis.h"

namespace fracmap::study {

struct SpecimenCacheStats {
  std::size_t generated = 0;    // genesis runs
  std::size_t loaded = 0;       // read from a cache file
  std::size_t memory_hits = 0;  // served from memory (or by waiting for another caller)
  std::size_t corrupt = 0;      // cache files that failed to decode (then regenerated)
  std::size_t write_errors = 0; // specimens that could not be written (still used)
};

class SpecimenCache {
 public:
  // dir: folder of the cache files (created when first needed); empty keeps
  // specimens in memory only.
  explicit SpecimenCache(std::filesystem::path dir);

  // The specimen for (material, spec). `threads` is the genesis thread count
  // (results do not depend on it). Throws what genesis or file I/O throws; a
  // failed genesis is retried by the next call.
  std::shared_ptr<const engine::Specimen> get(const engine::Material& material,
                                              const engine::SpecimenSpec& spec, int threads = 1);

  // Drops the in-memory copy of `key` (the file stays).
  void forget(const std::string& key);

  SpecimenCacheStats stats() const;
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path file_for(const std::string& key) const;

  // `<db>.cache/specimens`: the cache folder beside a database file.
  static std::filesystem::path dir_for_database(const std::filesystem::path& db_path);

 private:
  struct Entry {
    bool ready = false;
    std::shared_ptr<const engine::Specimen> value;
    std::string error;  // non-empty: the producer failed
  };

  // Reads `<key>.bin`; nullptr when absent or corrupt (counted).
  std::shared_ptr<const engine::Specimen> load_file(const std::string& key);
  void store_file(const std::string& key, const engine::Specimen& s) const;

  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;
  SpecimenCacheStats stats_;
};

}  // namespace fracmap::study
