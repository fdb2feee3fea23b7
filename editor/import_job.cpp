#include "import_job.h"

#include <utility>

namespace penmime::editor {

ImportJob::ImportJob(Document& document, AddRequest request) : total_(request.files.size()) {
  Edit edit = import_clips(request, [this](size_t done, size_t, const std::string& item) {
    done_.store(done, std::memory_order_relaxed);
    std::lock_guard lock(current_mutex_);
    current_ = item;
  });
  name_ = edit.name;
  worker_ = std::thread([this, &document, edit = std::move(edit)] {
    try {
      document.apply(edit);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
    finished_.store(true, std::memory_order_release);
  });
}

ImportJob::~ImportJob() {
  worker_.join();
}

std::string ImportJob::current_file() const {
  std::lock_guard lock(current_mutex_);
  return current_;
}

}  // namespace penmime::editor
