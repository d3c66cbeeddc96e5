// Recorded sequences: writer -> reader round trip is bit exact; a corrupt
// index fails naming file and line; a vanished image is a read error.
#include "tt/capture/recording.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

namespace tt::capture {
namespace {

namespace fs = std::filesystem;

std::string freshFolder(const std::string& name) {
  const fs::path path = fs::path(TT_BINARY_DIR) / "recording_test" / name;
  fs::remove_all(path);
  return path.string();
}

TEST(RecordingTest, RoundTripIsExact) {
  const std::string folder = freshFolder("roundtrip");
  std::mt19937 rng(3);
  std::vector<Frame> frames;
  {
    RecordingWriter writer(folder);
    for (std::uint64_t i = 0; i < 6; ++i) {
      Frame f;
      f.side = i % 2 == 0 ? camera::Side::kLeft : camera::Side::kRight;
      f.frame_id = i / 2;
      f.capture_time = 1'000'000'000 + static_cast<Nanos>(i / 2) * 8'000'000 + 17;
      f.image = cv::Mat(48, 64, CV_8UC3);
      cv::randu(f.image, 0, 256);
      writer.write(f);
      frames.push_back(f);
    }
    EXPECT_EQ(writer.framesWritten(), 6U);
  }
  RecordedSource source(RecordedSourceSettings{folder, false, false});
  EXPECT_EQ(source.size(), 6U);
  Frame out;
  for (const Frame& expected : frames) {
    ASSERT_EQ(source.read(out), ReadStatus::kFrame) << source.lastError();
    EXPECT_EQ(out.side, expected.side);
    EXPECT_EQ(out.frame_id, expected.frame_id);
    EXPECT_EQ(out.capture_time, expected.capture_time);
    EXPECT_EQ(cv::norm(out.image, expected.image, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(source.read(out), ReadStatus::kEndOfStream);
  // A second writer must not clobber the recording.
  EXPECT_THROW(RecordingWriter{folder}, SourceError);
}

TEST(RecordingTest, RestampKeepsSpacing) {
  const std::string folder = freshFolder("restamp");
  {
    RecordingWriter writer(folder);
    for (std::uint64_t i = 0; i < 2; ++i) {
      Frame f;
      f.frame_id = i;
      f.capture_time = 5 + static_cast<Nanos>(i) * 8'000'000;
      f.image = cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3));
      writer.write(f);
    }
  }
  RecordedSource source(RecordedSourceSettings{folder, false, true});
  Frame a;
  Frame b;
  const Nanos before = monotonicNow();
  ASSERT_EQ(source.read(a), ReadStatus::kFrame);
  ASSERT_EQ(source.read(b), ReadStatus::kFrame);
  EXPECT_GE(a.capture_time, before);
  EXPECT_EQ(b.capture_time - a.capture_time, 8'000'000);
}

std::string indexError(const std::string& name, const std::string& body) {
  const std::string folder = freshFolder(name);
  fs::create_directories(folder);
  std::ofstream(fs::path(folder) / "index.csv") << body;
  cv::Mat img(8, 8, CV_8UC3, cv::Scalar(0));
  (void)cv::imwrite((fs::path(folder) / "a.png").string(), img);
  try {
    RecordedSource source(RecordedSourceSettings{folder, false, false});
  } catch (const SourceError& e) {
    return e.what();
  }
  return {};
}

TEST(RecordingTest, CorruptIndexFailsNamingFileAndLine) {
  const std::string header = "side,frame_id,capture_time_ns,file\n";
  EXPECT_EQ(indexError("ok", header + "left,0,10,a.png\n"), "");
  const std::string side = indexError("side", header + "left,0,10,a.png\ncentre,1,20,a.png\n");
  EXPECT_NE(side.find("index.csv:3"), std::string::npos) << side;
  EXPECT_NE(side.find("side"), std::string::npos) << side;
  const std::string id = indexError("id", header + "left,-4,10,a.png\n");
  EXPECT_NE(id.find("frame_id"), std::string::npos) << id;
  const std::string time = indexError("time", header + "left,0,1e9,a.png\n");
  EXPECT_NE(time.find("capture_time_ns"), std::string::npos) << time;
  const std::string missing = indexError("missing", header + "left,0,10,b.png\n");
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  const std::string escape = indexError("escape", header + "left,0,10,../a.png\n");
  EXPECT_NE(escape.find("plain file name"), std::string::npos) << escape;
  const std::string fields = indexError("fields", header + "left,0,10\n");
  EXPECT_NE(fields.find("4 comma-separated"), std::string::npos) << fields;
  const std::string no_header = indexError("header", "left,0,10,a.png\n");
  EXPECT_NE(no_header.find("header"), std::string::npos) << no_header;
  EXPECT_THROW(RecordedSource(RecordedSourceSettings{freshFolder("absent"), false, false}),
               SourceError);
}

TEST(RecordingTest, UndecodableImageIsAReadError) {
  const std::string folder = freshFolder("garbage");
  fs::create_directories(folder);
  std::ofstream(fs::path(folder) / "index.csv") << "side,frame_id,capture_time_ns,file\n"
                                                   "left,0,10,junk.png\n";
  std::ofstream(fs::path(folder) / "junk.png") << "this is not a png";
  RecordedSource source(RecordedSourceSettings{folder, false, false});
  Frame out;
  EXPECT_EQ(source.read(out), ReadStatus::kError);
  EXPECT_NE(source.lastError().find("junk.png"), std::string::npos) << source.lastError();
}

}  // namespace
}  // namespace tt::capture
