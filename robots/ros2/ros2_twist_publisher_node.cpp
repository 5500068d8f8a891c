#include "ros2_twist_publisher_node.hpp"

#include <chrono>
#include <cstdlib>
#include <thread>

#include <dds/dds.h>

#include "Twist.h"
#include "gf/command.hpp"
#include "gf/log.hpp"
#include "gf/param_schema.hpp"
#include "twist_limits.hpp"

namespace gf {

namespace {
struct Ros2TwistParams : robots::TwistLimitParams {
  std::string topic = "cmd_vel";
  double rate = 10;
  long long domain = -1;
  static const ParamSchema<Ros2TwistParams>& schema() {
    static const auto s = ParamSchema<Ros2TwistParams>::build([](auto& d) {
      using P = Ros2TwistParams;
      d.field(&P::topic, "topic", "ROS 2 topic (no leading '/'; the DDS topic is rt/<topic>)");
      d.field(&P::rate, "rate", "publishing rate while a command is active (Hz)").above(0).at_most(1000);
      robots::declare_twist_limits<P>(d, "no fresh command for this long: publish zero and stop (s; at most 0.5, twist_mux's)");
      d.field(&P::domain, "domain", "DDS domain = ROS_DOMAIN_ID (-1: the ROS_DOMAIN_ID variable, else 0)").range(-1, 232);
    });
    return s;
  }
};
constexpr In<Command> kCommand{"COMMAND", "the active command (CommandPolicy)"};
}  // namespace

NodeSpec Ros2TwistPublisherNode::spec() {
  NodeSpec s;
  s.type = "Ros2TwistPublisher";
  s.summary = "Robot backend: geometry_msgs/msg/Twist to a ROS 2 robot over DDS, no ROS install (zero on stop/exit)";
  s.doc = "Publishes on DDS topic rt/<topic> (type geometry_msgs::msg::dds_::Twist_, reliable, keep last 10) through "
          "Eclipse Cyclone DDS at `rate` Hz while a motion command is active; a zero Twist on stop, on command timeout "
          "and on shutdown (Ctrl-C too). forward/backward = +-linear_speed, turn_left/right = +-angular_speed.";
  robots::add_speed_rules(s, Ros2TwistParams::schema());
  s.input(kCommand).params_from(Ros2TwistParams::schema());
  s.example = "- id: ros2\n  type: Ros2TwistPublisher\n  params: {topic: cmd_vel}\n  inputs: {COMMAND: command}";
  return s;
}

Status Ros2TwistPublisherNode::open(const Params& p) {
  const Ros2TwistParams cfg = Ros2TwistParams::schema().read(p);
  topic_ = cfg.topic;
  if (topic_.empty() || topic_.front() == '/') topic_ = topic_.empty() ? topic_ : topic_.substr(1);
  if (topic_.empty()) return Status::error("param 'topic': empty");
  rate_ = cfg.rate;
  if (const std::string e = spec().rule_error(p); !e.empty()) return Status::error(e);
  v_ = cfg.linear_speed;
  w_ = cfg.angular_speed;
  limits_ = cfg.limits();
  timeout_ = cfg.command_timeout;
  long long domain = cfg.domain;
  if (domain < 0) {
    const char* env = std::getenv("ROS_DOMAIN_ID");
    domain = env && *env ? std::atoll(env) : 0;
  }
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant_ < 0)
    return Status::error(std::string("cannot join DDS domain ") + std::to_string(domain) + ": " + dds_strretcode(participant_));
  const std::string dds_topic = "rt/" + topic_;
  const dds_entity_t topic = dds_create_topic(participant_, &geometry_msgs_msg_dds__Twist__desc, dds_topic.c_str(), nullptr, nullptr);
  if (topic < 0) return Status::error("cannot create DDS topic " + dds_topic + ": " + dds_strretcode(topic));
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  writer_ = dds_create_writer(participant_, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer_ < 0) return Status::error("cannot create a DDS writer on " + dds_topic + ": " + dds_strretcode(writer_));
  log().info("ros2: publishing geometry_msgs/msg/Twist on {} (DDS {}, domain {}) at {} Hz", topic_, dds_topic, domain, rate_);
  const dds_entity_t writer = writer_;
  pump_ = std::make_unique<robots::TwistPump>(rate_, timeout_, [writer](double v, double w) {
    geometry_msgs_msg_dds__Twist_ t{};
    t.linear.x = v;
    t.angular.z = w;
    dds_write(writer, &t);
  });
  pump_->start();
  return Status::ok();
}

Status Ros2TwistPublisherNode::process(ProcessContext& ctx) {
  const Twist2 tw = twist_of(ctx.in(kCommand), v_, w_, limits_);
  pump_->command(tw.v, tw.w);
  return Status::ok();
}

Status Ros2TwistPublisherNode::close() {
  if (pump_) {
    pump_->finish();  // the thread stops, then a zero on shutdown
    // Reliable delivery of the last zero to the readers before the writer goes away.
    dds_wait_for_acks(writer_, DDS_MSECS(500));
    log().info("ros2: {} Twist messages published on {}; zero sent at shutdown", pump_->sent(), topic_);
    pump_.reset();
  }
  if (participant_ > 0) {
    dds_delete(participant_);
    participant_ = 0;
  }
  return Status::ok();
}

Ros2TwistPublisherNode::~Ros2TwistPublisherNode() { close(); }

}  // namespace gf
