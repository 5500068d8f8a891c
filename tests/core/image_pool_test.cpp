// gf::ImagePool: a buffer comes back only once nothing but the pool holds it; sizes and types are kept apart; past
// its capacity the pool allocates without keeping, and a free buffer of another size makes room.
#include <gtest/gtest.h>

#include <thread>

#include "gf/image_pool.hpp"
#include "gf/types.hpp"

using gf::ImagePool;

namespace {
const char* kNoReuse = "a ThreadSanitizer build: the pool allocates every buffer (core/src/image_pool.cpp)";
}  // namespace

TEST(ImagePool, ABufferIsReusedOnlyWhenNoOneElseHoldsIt) {
  if (!ImagePool::reuses()) GTEST_SKIP() << kNoReuse;
  ImagePool pool(4);
  cv::Mat a = pool.get({64, 48}, CV_8UC1);
  const uchar* da = a.data;
  cv::Mat b = pool.get({64, 48}, CV_8UC1);  // a is still held: a second buffer
  EXPECT_NE(b.data, da);
  EXPECT_EQ(pool.allocated(), 2u);
  cv::Mat keep = b;  // a consumer keeps b
  a.release();
  b.release();
  cv::Mat c = pool.get({64, 48}, CV_8UC1);
  EXPECT_EQ(c.data, da) << "a was let go: it comes back";
  cv::Mat d = pool.get({64, 48}, CV_8UC1);
  EXPECT_NE(d.data, keep.data) << "b is still held by a consumer: never handed out";
  EXPECT_EQ(pool.reused(), 1u);
  EXPECT_EQ(d.size(), cv::Size(64, 48));
  EXPECT_EQ(d.type(), CV_8UC1);
}

TEST(ImagePool, SizesAndTypesAreKeptApart) {
  if (!ImagePool::reuses()) GTEST_SKIP() << kNoReuse;
  ImagePool pool(8);
  cv::Mat a = pool.get({64, 48}, CV_8UC1);
  const uchar* da = a.data;
  a.release();
  cv::Mat b = pool.get({64, 48}, CV_32SC1);
  EXPECT_NE(b.data, da);
  EXPECT_EQ(b.type(), CV_32SC1);
  cv::Mat c = pool.get({32, 24}, CV_8UC1);
  EXPECT_EQ(c.size(), cv::Size(32, 24));
  cv::Mat d = pool.get({64, 48}, CV_8UC1);
  EXPECT_EQ(d.data, da);
}

TEST(ImagePool, PastItsCapacityItAllocatesWithoutKeepingAndAFreeBufferMakesRoom) {
  if (!ImagePool::reuses()) GTEST_SKIP() << kNoReuse;
  ImagePool pool(2);
  cv::Mat a = pool.get({16, 16}, CV_8UC1), b = pool.get({16, 16}, CV_8UC1);
  cv::Mat c = pool.get({16, 16}, CV_8UC1);  // both kept ones are held
  EXPECT_EQ(pool.kept(), 2u);
  EXPECT_EQ(pool.allocated(), 3u);
  a.release();
  cv::Mat big = pool.get({640, 480}, CV_8UC1);  // a's slot, now free, takes the new size
  EXPECT_EQ(pool.kept(), 2u);
  big.release();
  EXPECT_NE(pool.get({640, 480}, CV_8UC1).data, nullptr);
  EXPECT_EQ(pool.reused(), 1u);
}

TEST(ImagePool, ABufferLetGoOnAnotherThreadComesBackAfterItsReaderIsDone) {
  if (!ImagePool::reuses()) GTEST_SKIP() << kNoReuse;
  // A consumer on another thread reads the image and lets go; the pool hands the buffer out again only after.
  ImagePool pool(2);
  for (int round = 0; round < 200; ++round) {
    cv::Mat img = pool.get({32, 32}, CV_8UC1);
    img.setTo(round % 256);
    std::uint64_t sum = 0;
    std::thread reader([m = img, &sum]() mutable {
      sum = static_cast<std::uint64_t>(cv::sum(m)[0]);
      m.release();
    });
    img.release();
    reader.join();
    EXPECT_EQ(sum, 32u * 32u * static_cast<unsigned>(round % 256)) << round;
  }
  EXPECT_LE(pool.allocated(), 2u);
  EXPECT_GE(pool.reused(), 198u);
}

TEST(ImagePool, EveryBufferIsNewInAThreadSanitizerBuildAndReusedOtherwise) {
  ImagePool pool(2);
  cv::Mat a = pool.get({16, 16}, CV_8UC1);
  const uchar* da = a.data;
  cv::Mat keep = pool.get({16, 16}, CV_8UC1);  // held, so the next buffer cannot land on it
  a.release();
  cv::Mat b = pool.get({16, 16}, CV_8UC1);
  if (ImagePool::reuses()) {
    EXPECT_EQ(b.data, da);
  }
  EXPECT_EQ(pool.reused(), ImagePool::reuses() ? 1u : 0u);
  EXPECT_EQ(pool.allocated(), ImagePool::reuses() ? 2u : 3u);
}
