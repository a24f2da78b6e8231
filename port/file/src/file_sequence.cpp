// FileSequence: a dataset behind the CameraPort contract (file_sequence.hpp).
#include <didslam/file/file_sequence.hpp>

#include <cmath>

namespace didslam::file {

namespace {
std::vector<std::int64_t> nanoseconds(const DatasetIndex& index) {
  if (index.frame_times_ns.size() == index.frame_paths.size()) return index.frame_times_ns;
  // An index built by hand with seconds only.
  std::vector<std::int64_t> ns(index.frame_paths.size(), 0);
  for (std::size_t i = 0; i < ns.size() && i < index.frame_times.size(); ++i)
    ns[i] = std::llround(index.frame_times[i] * 1e9);
  return ns;
}
}  // namespace

FileSequence::FileSequence(const DatasetIndex& index)
    : FileSequence(index.frame_paths, nanoseconds(index)) {}

FileSequence::FileSequence(std::vector<std::string> paths, std::vector<std::int64_t> times_ns)
    : paths_(std::move(paths)), times_ns_(std::move(times_ns)) {
  times_ns_.resize(paths_.size(), 0);  // a bug in the caller, made harmless
}

Status FileSequence::fail(Status s, std::string message) {
  last_error_ = std::move(message);
  return s;
}

Status FileSequence::doOpen() {
  if (paths_.empty()) return fail(Status::kNotFound, "open: the dataset index has no frames");
  // The first frame that decodes fixes the size of the sequence; frames
  // before it are reported by acquire() in their turn.
  Status first_failure = Status::kOk;
  std::string first_error;
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    const Status s = decoder_.decodeFile(paths_[i], &image_, &error_scratch_);
    if (s == Status::kOk) {
      width_ = image_.width;
      height_ = image_.height;
      decoded_index_ = i;
      next_ = 0;
      bad_frames_ = 0;
      last_error_.clear();
      return Status::kOk;
    }
    if (first_failure == Status::kOk) {
      first_failure = s;
      first_error = error_scratch_;
    }
  }
  // kNotFound for a missing file is a bad frame, not a missing dataset.
  const Status s = first_failure == Status::kUnsupportedFormat ? Status::kUnsupportedFormat : Status::kBadData;
  return fail(s, "open: none of the " + std::to_string(paths_.size()) + " frames could be decoded; the first: " +
                     first_error);
}

Status FileSequence::doConfigure(const CameraRequest& request, CameraFormat* granted) {
  if ((request.width != 0 && request.width != width_) || (request.height != 0 && request.height != height_))
    return fail(Status::kUnsupportedFormat, "configure: the dataset's frames are " + std::to_string(width_) + "x" +
                                                std::to_string(height_) + ", not the " +
                                                std::to_string(request.width) + "x" +
                                                std::to_string(request.height) + " requested");
  granted->width = width_;
  granted->height = height_;
  const std::size_t n = times_ns_.size();
  const std::int64_t span = n >= 2 ? times_ns_[n - 1] - times_ns_[0] : 0;
  granted->fps = span > 0 ? double(n - 1) * 1e9 / double(span) : 0.0;
  return Status::kOk;
}

// Nothing to start: frames are read on demand.
Status FileSequence::doStart() { return Status::kOk; }

Status FileSequence::doAcquire(int /*timeout_ms: files never wait*/, Frame* frame) {
  if (next_ >= paths_.size()) return Status::kEndOfStream;
  const std::size_t i = next_++;
  if (i != decoded_index_) {
    const Status s = decoder_.decodeFile(paths_[i], &image_, &error_scratch_);
    if (s != Status::kOk) {
      ++bad_frames_;
      // The decoder's image is unchanged on error; what it holds is still
      // the frame decoded_index_ names.
      return fail(Status::kBadData, error_scratch_);
    }
    decoded_index_ = i;
    if (image_.width != width_ || image_.height != height_) {
      ++bad_frames_;
      return fail(Status::kBadData, paths_[i] + ": size " + std::to_string(image_.width) + "x" +
                                        std::to_string(image_.height) + " differs from the sequence's " +
                                        std::to_string(width_) + "x" + std::to_string(height_) +
                                        ": frame skipped");
    }
  }
  frame->image = image_.view();
  frame->timestamp_ns = times_ns_[i];
  frame->sequence = static_cast<std::uint32_t>(i);
  return Status::kOk;
}

// The frame's pixels live in image_ until the next decode: nothing to give back.
Status FileSequence::doRelease() { return Status::kOk; }

Status FileSequence::doStop() { return Status::kOk; }

void FileSequence::doClose() {
  next_ = 0;
  decoded_index_ = SIZE_MAX;
  width_ = height_ = 0;
}

}  // namespace didslam::file
