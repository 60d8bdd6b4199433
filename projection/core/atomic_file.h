#pragma once
// Output files appear whole or not at all: write to a temporary file in the
// same folder, then rename over the target (atomic on POSIX file systems).
// A temporary is named ".<stem>.tmp-<pid>-<random><ext>"; one left by a
// killed run (its process gone) is removed by the next AtomicFile made in the
// same folder.

#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace dome {

class AtomicFile {
 public:
  // Opens a temporary file beside `path`. The temporary keeps the target's
  // extension so that writers that choose a format by extension (cv::imwrite)
  // can write to temp_path() directly.
  // Also sweeps the folder's stale temporaries unless `sweep_stale` is
  // false (an OutputSet sweeps each folder once).
  explicit AtomicFile(std::string path, bool sweep_stale = true);
  ~AtomicFile();  // removes the temporary unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temp_path() const { return temp_path_; }
  const std::string& path() const { return path_; }

  // Flushes, closes and renames; throws InputError naming the path when the
  // data cannot be written (a full disk) or put in place (a folder there).
  void commit();
  // commit() in two steps, for OutputSet: finish() flushes and closes (the
  // step that can fail for want of space), put_in_place() renames.
  void finish();
  void put_in_place();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `contents` to `path` atomically.
void write_file_atomic(const std::string& path, const std::string& contents);

// Removes the temporaries of AtomicFiles in `folder` whose process no longer
// runs (a run killed between writing and renaming); returns how many.
// Temporaries of running processes are left alone.
int sweep_stale_temporaries(const std::string& folder);

// All outputs of one run, put in place together: each is written to its
// temporary as the run goes, and commit() renames them only once every one
// has been written. A run that fails, or is killed, before commit() leaves
// none of them (its temporaries are swept by the next run); one that
// succeeds leaves all.
//
//   OutputSet out;
//   out.write(a.out, frame_png);         // or write_image(out.add(path), image)
//   out.write(a.mesh_out, mesh_text);
//   out.commit();
class OutputSet {
 public:
  AtomicFile& add(const std::string& path);
  void write(const std::string& path, const std::string& contents);
  // Finishes every file (InputError naming the first that cannot be
  // written), then renames each into place.
  void commit();
  size_t size() const { return files_.size(); }

 private:
  std::vector<std::unique_ptr<AtomicFile>> files_;
  std::vector<std::string> swept_folders_;
};

}  // namespace dome
