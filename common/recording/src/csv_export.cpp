#include "hil/recording/csv_export.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "hil/recording/types.h"
#include "hil/rig/topics.h"
#include "hil/run/run_csv.h"

namespace hil::recording {

namespace fs = std::filesystem;

namespace {

class File {
 public:
  explicit File(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "w")) {
    if (f_ == nullptr) throw std::runtime_error(path + ": cannot create");
  }
  ~File() {
    if (f_ != nullptr) std::fclose(f_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  void put(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), f_) != s.size()) throw std::runtime_error(path_ + ": write error (disk full?)");
  }
  void close() {
    const bool bad = std::ferror(f_) != 0;
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (bad || rc != 0) throw std::runtime_error(path_ + ": write error (disk full?)");
  }

 private:
  std::string path_;
  std::FILE* f_;
};

}  // namespace

std::string csv_file_name(const std::string& topic) {
  std::string s = topic;
  for (char& c : s) {
    if (c == '/' || c == '\\' || c == ':' || c == ' ') c = '_';
  }
  return s + ".csv";
}

CsvExportResult export_csv(const SessionReader& session, const std::string& dir, const CsvExportOptions& options) {
  CsvExportResult result;
  std::vector<const TopicRecord*> topics;
  if (options.topics.empty()) {
    for (const auto& t : session.topics()) topics.push_back(&t);
  } else {
    for (const auto& n : options.topics) topics.push_back(&session.topic(n));
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot create the output directory");

  if (options.per_topic) {
    struct Out {
      std::unique_ptr<File> file;
      std::vector<std::string> columns;
      bool header = false;
    };
    std::map<std::int64_t, Out> outs;
    SessionReader::Range range;
    for (const auto* t : topics) {
      if (t->type == nullptr) continue;  // unknown type: no fields to flatten
      range.topic_ids.push_back(t->id);
      const std::string path = (fs::path(dir) / csv_file_name(t->name)).string();
      outs[t->id].file = std::make_unique<File>(path);
      result.files.push_back(path);
    }
    std::vector<Field> fields;
    if (!range.topic_ids.empty()) {
      session.for_each_message(range, [&](const MessageRecord& m) {
        const TopicRecord* t = session.find_topic(m.topic_id);
        Out& o = outs.at(m.topic_id);
        if (!flatten(*t->type, m.data, fields)) {
          result.undecodable.add(t->name, m.id);
          return true;
        }
        if (!o.header) {
          std::string h = "source_ns,reception_ns,sequence";
          for (const auto& f : fields) {
            h += "," + f.name;
            o.columns.push_back(f.name);
          }
          o.file->put(h + "\n");
          o.header = true;
        }
        std::string line = std::to_string(m.source_ns) + "," + std::to_string(m.reception_ns) + "," +
                           std::to_string(m.sequence);
        for (const auto& f : fields) line += "," + f.csv();
        line += "\n";
        o.file->put(line);
        return true;
      });
    }
    for (auto& [id, o] : outs) {
      if (!o.header) {
        // No message: a header from the type's default sample would be a guess; write the fixed columns.
        o.file->put("source_ns,reception_ns,sequence\n");
      }
      o.file->close();
    }
  }

  if (options.run_csv) {
    const char* need[] = {"hil/plant_truth", "hil/plant_state", "hil/force_demand", "hil/valve_command"};
    std::string missing;
    for (const char* n : need) {
      if (session.find_topic(n) == nullptr) missing += (missing.empty() ? "" : ", ") + std::string(n);
    }
    if (!missing.empty()) {
      result.run_skipped = "the session lacks " + missing;
    } else {
      const std::string path = (fs::path(dir) / "run.csv").string();
      run::RunCsvWriter w(path);
      result.run = join_run(session, join_params(session), [&](const run::RunRow& r) { w.write(r); });
      w.close();
      result.run_written = true;
      result.files.push_back(path);
      result.undecodable.merge(result.run.undecodable);
    }
  }
  return result;
}

}  // namespace hil::recording
