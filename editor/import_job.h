#pragma once
// Importing many files takes seconds: the edit runs on a worker thread while
// the window shows its progress. Until finished() the Document belongs to the
// worker, so the caller must not touch it (the editor draws only the progress
// window meanwhile); the import is still one undoable edit.

#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>

#include "document.h"

namespace penmime::editor {

class ImportJob {
 public:
  // Starts importing `request` into `document`, which must outlive the job.
  ImportJob(Document& document, AddRequest request);
  ImportJob(const ImportJob&) = delete;
  ~ImportJob();

  bool finished() const { return finished_.load(std::memory_order_acquire); }
  // Files done of total, and the file being read now.
  size_t done() const { return done_.load(std::memory_order_relaxed); }
  size_t total() const { return total_; }
  std::string current_file() const;
  // After finished(): "" when the import went in, else the reason nothing changed.
  const std::string& error() const { return error_; }
  const std::string& name() const { return name_; }

 private:
  size_t total_;
  std::string name_;
  std::atomic<size_t> done_{0};
  std::atomic<bool> finished_{false};
  mutable std::mutex current_mutex_;
  std::string current_, error_;
  std::thread worker_;
};

}  // namespace penmime::editor
