// platform/sim/image_read against OpenCV's imgcodecs as the reference decoder: the test data and
// generated files of every kind the reader accepts decode to the same pixels, in all modes.
#include "platform/sim/image_read.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

using zvp::Image;
using zvp::ImageLoad;
namespace fs = std::filesystem;

std::string tmp(const std::string& name) {
  return (fs::temp_directory_path() / ("zvp_image_read_" + std::to_string(getpid()) + "_" + name)).string();
}

// The pixels of `m` (8-bit, 1 or 3 channels) as an Image.
Image of_mat(const cv::Mat& m) {
  Image img;
  img.width = static_cast<unsigned>(m.cols), img.height = static_cast<unsigned>(m.rows);
  img.channels = static_cast<unsigned>(m.channels());
  for (int r = 0; r < m.rows; ++r) img.data.insert(img.data.end(), m.ptr<uint8_t>(r), m.ptr<uint8_t>(r) + m.cols * m.channels());
  return img;
}

void expect_same(const Image& got, const cv::Mat& want, const std::string& what) {
  ASSERT_FALSE(want.empty()) << what;
  ASSERT_EQ(want.depth(), CV_8U) << what;
  const Image w = of_mat(want);
  ASSERT_FALSE(got.empty()) << what;
  EXPECT_EQ(got.width, w.width) << what;
  EXPECT_EQ(got.height, w.height) << what;
  EXPECT_EQ(got.channels, w.channels) << what;
  EXPECT_TRUE(got.data == w.data) << what << ": pixels differ";
}

// All three modes of `path` equal cv::imread's grey, colour and unchanged decodings.
void expect_like_opencv(const std::string& path) {
  expect_same(zvp::read_image(path, ImageLoad::kGrey), cv::imread(path, cv::IMREAD_GRAYSCALE), path + " grey");
  expect_same(zvp::read_image(path, ImageLoad::kColour), cv::imread(path, cv::IMREAD_COLOR), path + " colour");
  // As stored: one channel for a grey file, else three.
  const bool grey = cv::imread(path, cv::IMREAD_UNCHANGED).channels() == 1;
  expect_same(zvp::read_image(path, ImageLoad::kAsStored),
              cv::imread(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR), path + " as stored");
}

cv::Mat random_mat(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  std::mt19937 rng(seed);
  const size_t n = m.total() * m.elemSize();
  for (size_t i = 0; i < n; ++i) m.data[i] = static_cast<uint8_t>(rng() >> 24);
  return m;
}

TEST(ImageRead, TestDataDecodesAsOpenCvDoes) {
  unsigned files = 0;
  for (const auto& dir : {"stereo", "gtsrb", "gtsrb_table42"})
    for (const auto& e : fs::directory_iterator(std::string(ZVP_TEST_DATA) + "/" + dir)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".png" && ext != ".ppm") continue;
      expect_like_opencv(e.path().string());
      ++files;
    }
  EXPECT_GE(files, 50u);
}

TEST(ImageRead, GeneratedPngAndPnmDecodeAsOpenCvDoes) {
  struct Case {
    const char* name;
    int type;
  };
  const Case cases[] = {{"grey.png", CV_8UC1}, {"colour.png", CV_8UC3}, {"alpha.png", CV_8UC4},
                        {"grey16.png", CV_16UC1}, {"colour16.png", CV_16UC3}, {"grey.pgm", CV_8UC1},
                        {"colour.ppm", CV_8UC3}};
  unsigned seed = 1;
  for (const Case& c : cases) {
    const std::string path = tmp(c.name);
    ASSERT_TRUE(cv::imwrite(path, random_mat(37, 53, c.type, seed++))) << path;
    expect_like_opencv(path);
    fs::remove(path);
  }
}

TEST(ImageRead, AsciiPnmWithCommentsAndSmallMaxval) {
  const std::string pgm = tmp("ascii.pgm"), ppm = tmp("ascii.ppm");
  {
    std::ofstream f(pgm);
    f << "P2\n# a comment\n3 2\n# another\n100\n0 50 100\n  1 99\n7\n";
    std::ofstream g(ppm);
    g << "P3 2 1 255 255 0 0 0 10 200\n";
  }
  const Image a = zvp::read_image(pgm, ImageLoad::kAsStored);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.width, 3u);
  EXPECT_EQ(a.height, 2u);
  EXPECT_EQ(a.channels, 1u);
  EXPECT_EQ(a.data, (std::vector<uint8_t>{0, 128, 255, 3, 252, 18}));  // v * 255 / 100, rounded
  const Image b = zvp::read_image(ppm, ImageLoad::kColour);
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(b.data, (std::vector<uint8_t>{0, 0, 255, 200, 10, 0}));  // B, G, R
  expect_same(zvp::read_image(ppm, ImageLoad::kGrey), cv::imread(ppm, cv::IMREAD_GRAYSCALE), ppm + " grey");
  fs::remove(pgm);
  fs::remove(ppm);
}

TEST(ImageRead, UnreadableFilesGiveAnEmptyImage) {
  EXPECT_TRUE(zvp::read_image("/nonexistent/x.png", ImageLoad::kGrey).empty());
  const std::string jpg = tmp("x.jpg"), cut = tmp("cut.png"), pnm = tmp("cut.pgm"), txt = tmp("x.txt");
  ASSERT_TRUE(cv::imwrite(jpg, random_mat(8, 8, CV_8UC1, 3)));
  EXPECT_TRUE(zvp::read_image(jpg, ImageLoad::kGrey).empty());
  ASSERT_TRUE(cv::imwrite(cut, random_mat(64, 64, CV_8UC1, 4)));
  fs::resize_file(cut, fs::file_size(cut) / 2);
  EXPECT_TRUE(zvp::read_image(cut, ImageLoad::kGrey).empty());
  {
    std::ofstream f(pnm);
    f << "P5\n4 4\n255\nabc";
    std::ofstream g(txt);
    g << "not an image\n";
  }
  EXPECT_TRUE(zvp::read_image(pnm, ImageLoad::kGrey).empty());
  EXPECT_TRUE(zvp::read_image(txt, ImageLoad::kGrey).empty());
  for (const auto& p : {jpg, cut, pnm, txt}) fs::remove(p);
}

TEST(ImageRead, WrittenPngReadsBackWithOpenCv) {
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat m = random_mat(21, 34, type, 7);
    const std::string path = tmp("written.png");
    ASSERT_TRUE(zvp::write_png(path, of_mat(m)));
    expect_same(of_mat(m), cv::imread(path, cv::IMREAD_UNCHANGED), path);
    fs::remove(path);
  }
  EXPECT_FALSE(zvp::write_png("/nonexistent/x.png", of_mat(random_mat(2, 2, CV_8UC1, 1))));
}

}  // namespace
