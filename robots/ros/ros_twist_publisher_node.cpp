#include "ros_twist_publisher_node.hpp"

#include <chrono>
#include <thread>

#include <geometry_msgs/Twist.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>

#include "gf/command.hpp"
#include "gf/log.hpp"
#include "gf/param_schema.hpp"
#include "twist_limits.hpp"

namespace gf {

namespace {
struct RosTwistParams : robots::TwistLimitParams {
  std::string topic = "/cmd_vel";
  double rate = 10;
  std::string node_name = "gestureflow";
  double master_timeout = 3;
  static const ParamSchema<RosTwistParams>& schema() {
    static const auto s = ParamSchema<RosTwistParams>::build([](auto& d) {
      using P = RosTwistParams;
      d.field(&P::topic, "topic", "Twist topic (a real Kobuki: /mobile_base/commands/velocity)");
      d.field(&P::rate, "rate", "publishing rate while a command is active (Hz)").above(0).at_most(1000);
      robots::declare_twist_limits<P>(d, "no fresh command for this long: publish zero and stop (s; at most 0.5, twist_mux's)");
      d.field(&P::node_name, "node_name", "ROS node name");
      d.field(&P::master_timeout, "master_timeout", "seconds to wait for the ROS master at open()").above(0).at_most(600);
    });
    return s;
  }
};
constexpr In<Command> kCommand{"COMMAND", "the active command (CommandPolicy)"};
}  // namespace


struct RosTwistPublisherNode::Ros {
  std::unique_ptr<ros::NodeHandle> nh;
  ros::CallbackQueue queue;  // the publisher's connect callbacks, run on the publishing thread
  ros::Publisher pub;
};

namespace {
double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

NodeSpec RosTwistPublisherNode::spec() {
  NodeSpec s;
  s.type = "RosTwistPublisher";
  s.summary = "Robot backend: geometry_msgs/Twist to a real robot over ROS 1 (10 Hz while moving, zero on stop/exit)";
  s.doc = "Publishes on `topic` through roscpp at `rate` Hz while a motion command is active; a zero Twist on stop, "
          "on command timeout and on shutdown (Ctrl-C too). forward/backward = +-linear_speed, turn_left/right = "
          "+-angular_speed. A subscriber that connects gets a zero Twist first. Needs a ROS master at "
          "ROS_MASTER_URI (clear error if none); a lost master is polled every second from the publishing thread "
          "(the pipeline is not blocked, connected subscribers keep receiving), and when it is back the topic is "
          "registered with it again.";
  robots::add_speed_rules(s, RosTwistParams::schema());
  s.input(kCommand).params_from(RosTwistParams::schema());
  s.example = "- id: ros\n  type: RosTwistPublisher\n  params: {topic: /cmd_vel}\n  inputs: {COMMAND: command}";
  return s;
}

Status RosTwistPublisherNode::open(const Params& p) {
  const RosTwistParams cfg = RosTwistParams::schema().read(p);
  topic_ = cfg.topic;
  rate_ = cfg.rate;
  if (const std::string e = spec().rule_error(p); !e.empty()) return Status::error(e);
  v_ = cfg.linear_speed;
  w_ = cfg.angular_speed;
  limits_ = cfg.limits();
  timeout_ = cfg.command_timeout;
  if (!ros::isInitialized()) {
    ros::M_string remap;
    ros::init(remap, cfg.node_name, ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  }
  const double wait = cfg.master_timeout;
  const double t0 = now_s();
  while (!ros::master::check()) {
    if (now_s() - t0 > wait)
      return Status::error("no ROS master at " + ros::master::getURI() +
                           " (start roscore, or set ROS_MASTER_URI to where it runs)");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ros_ = std::make_unique<Ros>();
  ros_->nh = std::make_unique<ros::NodeHandle>();
  // Every subscriber that connects gets a zero Twist first, to it alone: a driver started (again) while the
  // pipeline runs, or one that finds the publisher through a master that came back, starts from a stop.
  ros::AdvertiseOptions ao;
  ao.init<geometry_msgs::Twist>(topic_, 10, [](const ros::SingleSubscriberPublisher& s) { s.publish(geometry_msgs::Twist()); });
  ao.callback_queue = &ros_->queue;
  ros_->pub = ros_->nh->advertise(ao);
  log().info("ros: publishing geometry_msgs/Twist on {} at {} Hz (master {})", topic_, rate_, ros::master::getURI());
  last_check_ = now_s();
  pump_ = std::make_unique<robots::TwistPump>(
      rate_, timeout_,
      [this](double v, double w) {
        geometry_msgs::Twist t;
        t.linear.x = v;
        t.angular.z = w;
        ros_->pub.publish(t);
      },
      [this] {
        ros_->queue.callAvailable();
        check_master();
      });
  pump_->start();
  return Status::ok();
}

Status RosTwistPublisherNode::process(ProcessContext& ctx) {
  const Twist2 tw = twist_of(ctx.in(kCommand), v_, w_, limits_);
  pump_->command(tw.v, tw.w);
  return Status::ok();
}

void RosTwistPublisherNode::check_master() {
  if (now_s() - last_check_ < 1.0) return;
  last_check_ = now_s();
  const bool ok = ros::master::check();
  if (!ok && master_ok_) log().warn("ros: the master at {} is gone; retrying every second", ros::master::getURI());
  if (ok && !master_ok_) {
    // A master started again knows nothing of this node. roscpp registers a topic only when it is first advertised
    // (advertising it again just reuses the publication), so register the publication we have with the master
    // directly: subscribers connected all along keep their connection, new ones find it.
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = ros_->pub.getTopic();
    args[2] = std::string(ros::message_traits::datatype<geometry_msgs::Twist>());
    args[3] = ros::XMLRPCManager::instance()->getServerURI();
    if (ros::master::execute("registerPublisher", args, result, payload, false)) {
      log().info("ros: the master is back; {} registered with it again", ros_->pub.getTopic());
    } else {
      log().warn("ros: the master is back but refused to register {}; retrying in a second", ros_->pub.getTopic());
      return;  // master_ok_ stays false: the next check tries again
    }
  }
  master_ok_ = ok;
}

Status RosTwistPublisherNode::close() {
  if (pump_) {
    pump_->finish();  // the thread stops, then a zero on shutdown
    // Give the transport a moment to flush to the subscribers before the publisher goes away.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    log().info("ros: {} Twist messages published on {}; zero sent at shutdown", pump_->sent(), topic_);
    pump_.reset();
  }
  if (ros_) {
    ros_->pub.shutdown();
    ros_.reset();
  }
  return Status::ok();
}

RosTwistPublisherNode::RosTwistPublisherNode() = default;
RosTwistPublisherNode::~RosTwistPublisherNode() { close(); }

}  // namespace gf
