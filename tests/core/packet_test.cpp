#include <gtest/gtest.h>

#include "gf/types.hpp"

using namespace gf;

TEST(Packet, CarriesTypeAndHeader) {
  Frame f;
  f.bgr = cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  Packet p = Packet::make(f, 7, 0.25);
  EXPECT_FALSE(p.empty());
  EXPECT_EQ(p.type(), PortType::Frame);
  EXPECT_EQ(p.seq(), 7u);
  EXPECT_DOUBLE_EQ(p.timestamp(), 0.25);
  EXPECT_EQ(p.get<Frame>().bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
}

TEST(Packet, WrongTypeIsAnErrorNotACast) {
  Packet p = Packet::make(Mask{}, 1, 0);
  EXPECT_THROW(p.get<Frame>(), std::logic_error);
  try {
    p.get<Gesture>();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "packet of type Mask read as Gesture");
  }
  EXPECT_THROW(Packet().get<Mask>(), std::logic_error);
}

TEST(Packet, CopiesShareThePayload) {
  Frame f;
  f.bgr = cv::Mat(480, 640, CV_8UC3);
  Packet a = Packet::make(f, 1, 0);
  Packet b = a;
  Packet c = a.restamped(9, 1.5);
  EXPECT_EQ(&a.get<Frame>(), &b.get<Frame>());
  EXPECT_EQ(&a.get<Frame>(), &c.get<Frame>());
  EXPECT_EQ(c.seq(), 9u);
  EXPECT_EQ(a.seq(), 1u);
}

TEST(Packet, PortTypeNames) {
  EXPECT_STREQ(port_type_name(PortType::HandRegions), "HandRegions");
  EXPECT_STREQ(port_type_name(PortType::RobotState), "RobotState");
}
