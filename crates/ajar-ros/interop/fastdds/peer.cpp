// A ROS 2 peer built on eProsima Fast DDS (Humble's default middleware), for checking ajar's
// ROS 2 interface against it: the topics, services and action services of stretch_driver as
// rmw_fastrtps_cpp lays them on DDS. Run by .ci/interop.sh (built by build.sh).
//
//   peer publish   --domain D [--seconds S]        JointState on rt/stretch/joint_states
//   peer subscribe --domain D [--count N]          reads joint states from ajar, checks them
//   peer trigger   --domain D [--service NAME]     calls a std_srvs/Trigger, wants success
//   peer image     --domain D [--width W --height H]  one rgb8 colour image, checked
//   peer action    --domain D                      FollowJointTrajectory send_goal + get_result
//   peer publish-image --domain D [--seconds S]    (a diagnostic) images as the sim-driver sends
//   (all: --timeout T seconds, after which the check fails; --socket-buffer BYTES, the UDP
//   sockets' receive buffer, 4 MiB unless given, 0 for the OS default)
//
// As ROS 2 does: domain id -> the standard RTPS ports; topics "rt/<name>", services
// "rq/<name>Request" and "rr/<name>Reply"; type names "<pkg>::msg::dds_::<Type>_"; a service
// request carries no header in its payload: the client writes it with the related sample
// identity's writer GUID set to its reply reader's GUID, the server answers with the related
// sample identity set to (that GUID, the request's sequence number) (rmw_fastrtps_shared_cpp
// rmw_request.cpp / rmw_response.cpp). Discovery stays on loopback: UDPv4 on 127.0.0.1 only
// (as ROS_LOCALHOST_ONLY=1 does) with 127.0.0.1 as initial peer, for sandboxes without
// multicast on lo.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/WriteParams.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "ros2_types.h"
#include "ros2_typesPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::SequenceNumber_t;
using eprosima::fastrtps::rtps::WriteParams;
using Clock = std::chrono::steady_clock;

namespace bi = builtin_interfaces::msg::dds_;
namespace sm = sensor_msgs::msg::dds_;
namespace ss = std_srvs::srv::dds_;
namespace ca = control_msgs::action::dds_;

struct Args {
    std::string mode;
    int domain = 0;
    double seconds = 20.0;
    int count = 20;
    double timeout = 30.0;
    std::string service = "/switch_to_position_mode";
    uint32_t width = 640;
    uint32_t height = 480;
    // SO_RCVBUF of the peer's UDP sockets. Fast DDS leaves it at the OS default (often 208 KiB),
    // which drops fragments of a 900 kB image sent at once; 4 MiB, as Fast DDS's advice for
    // large data and Cyclone DDS's and RustDDS's own defaults do. 0: the OS default.
    uint32_t socket_buffer = 4 * 1024 * 1024;
};

static void fail_usage(const char* what) {
    std::fprintf(stderr, "peer: %s\nusage: peer publish|subscribe|trigger|image|action "
                         "--domain D [--seconds S] [--count N] [--timeout T] [--service NAME] "
                         "[--width W] [--height H] [--socket-buffer BYTES]\n", what);
    std::exit(2);
}

static Args parse(int argc, char** argv) {
    if (argc < 2) fail_usage("no mode");
    Args a;
    a.mode = argv[1];
    for (int k = 2; k < argc; k += 2) {
        if (k + 1 >= argc) fail_usage("an option without its value");
        std::string o = argv[k];
        const char* v = argv[k + 1];
        if (o == "--domain") a.domain = std::atoi(v);
        else if (o == "--seconds") a.seconds = std::atof(v);
        else if (o == "--count") a.count = std::atoi(v);
        else if (o == "--timeout") a.timeout = std::atof(v);
        else if (o == "--service") a.service = v;
        else if (o == "--width") a.width = static_cast<uint32_t>(std::atol(v));
        else if (o == "--height") a.height = static_cast<uint32_t>(std::atol(v));
        else if (o == "--socket-buffer") a.socket_buffer = static_cast<uint32_t>(std::atol(v));
        else fail_usage(("unknown option " + o).c_str());
    }
    return a;
}

// ROS 2's QoS for the kinds of endpoint (ajar's crates/ajar-ros/src/interface/qos.rs).
struct Qos {
    int depth;
    bool transient_local;
};
static const Qos JOINT_STATE_QOS{1, false};  // reliable, volatile, keep last 1
static const Qos CAMERA_QOS{2, false};       // reliable, volatile, keep last 2
static const Qos SERVICE_QOS{10, false};     // ROS 2's services default: keep last 10

static DataWriterQos writer_qos(Publisher* p, const Qos& q) {
    DataWriterQos w = p->get_default_datawriter_qos();
    w.reliability().kind = RELIABLE_RELIABILITY_QOS;
    w.durability().kind = q.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS
                                            : VOLATILE_DURABILITY_QOS;
    w.history().kind = KEEP_LAST_HISTORY_QOS;
    w.history().depth = q.depth;
    // As rmw_fastrtps_cpp: samples of unbounded types reallocated as they grow.
    w.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    return w;
}

static DataReaderQos reader_qos(Subscriber* s, const Qos& q) {
    DataReaderQos r = s->get_default_datareader_qos();
    r.reliability().kind = RELIABLE_RELIABILITY_QOS;
    r.durability().kind = q.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS
                                            : VOLATILE_DURABILITY_QOS;
    r.history().kind = KEEP_LAST_HISTORY_QOS;
    r.history().depth = q.depth;
    r.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    return r;
}

// One participant, as a ROS 2 node's (rmw_fastrtps_cpp) with ROS_LOCALHOST_ONLY=1, plus
// 127.0.0.1 as initial peer (Fast DDS then announces itself to the well-known SPDP unicast
// ports of participants 0..11 there, as RustDDS does).
struct Node {
    DomainParticipant* participant = nullptr;
    Publisher* publisher = nullptr;
    Subscriber* subscriber = nullptr;
    std::map<std::string, Topic*> topics;

    // `socket_buffer`: the UDP sockets' SO_RCVBUF (bytes, 0: the OS default).
    Node(int domain, uint32_t socket_buffer) {
        DomainParticipantQos q = PARTICIPANT_QOS_DEFAULT;
        q.name("ajar_interop_fastdds");
        q.transport().use_builtin_transports = false;
        auto udp = std::make_shared<UDPv4TransportDescriptor>();
        udp->interfaceWhiteList.emplace_back("127.0.0.1");
        udp->maxInitialPeersRange = 12;
        udp->receiveBufferSize = socket_buffer;
        q.transport().user_transports.push_back(udp);
        Locator_t peer;
        peer.kind = LOCATOR_KIND_UDPv4;
        IPLocator::setIPv4(peer, 127, 0, 0, 1);
        peer.port = 0;  // every participant id's well-known port
        q.wire_protocol().builtin.initialPeersList.push_back(peer);
        // rmw_fastrtps marks a ROS 2 participant with its security enclave.
        std::string enclave = "enclave=/;";
        q.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(),
                                                                             enclave.end()));
        participant = DomainParticipantFactory::get_instance()->create_participant(domain, q);
        if (!participant) {
            std::fprintf(stderr, "Fast DDS: could not create the participant\n");
            std::exit(1);
        }
        publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
        subscriber = participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
    }

    ~Node() {
        participant->delete_contained_entities();
        DomainParticipantFactory::get_instance()->delete_participant(participant);
    }

    Topic* topic(const std::string& name, TopicDataType* type) {
        auto found = topics.find(name);
        if (found != topics.end()) return found->second;
        TypeSupport support(type);
        if (participant->find_type(support.get_type_name()) == nullptr)
            support.register_type(participant);
        else
            delete type;
        Topic* t = participant->create_topic(name, support.get_type_name(), TOPIC_QOS_DEFAULT);
        if (!t) {
            std::fprintf(stderr, "Fast DDS: could not create the topic %s\n", name.c_str());
            std::exit(1);
        }
        topics[name] = t;
        return t;
    }

    DataWriter* writer(const std::string& name, TopicDataType* type, const Qos& q) {
        return publisher->create_datawriter(topic(name, type), writer_qos(publisher, q));
    }

    DataReader* reader(const std::string& name, TopicDataType* type, const Qos& q) {
        return subscriber->create_datareader(topic(name, type), reader_qos(subscriber, q));
    }
};

// Now plus `s` seconds.
static Clock::time_point after_s(double s) {
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(s));
}

static double seconds_left(Clock::time_point deadline) {
    return std::chrono::duration<double>(deadline - Clock::now()).count();
}

static Duration_t wait_slice(Clock::time_point deadline, double most = 0.2) {
    double s = std::max(0.001, std::min(most, seconds_left(deadline)));
    return Duration_t(s);
}

// ---- publish: JointState as the Cyclone DDS check sends it ------------------------------------

static int publish(const Args& a) {
    Node node(a.domain, a.socket_buffer);
    DataWriter* w = node.writer("rt/stretch/joint_states", new sm::JointState_PubSubType(),
                                JOINT_STATE_QOS);
    sm::JointState_ msg;
    msg.header().frame_id("base_link");
    msg.name({"joint_lift", "wrist_extension", "joint_wrist_yaw", "joint_head_pan"});
    msg.position({0.6125, 0.25, 1.5, -0.75});
    msg.velocity({});
    msg.effort({1.0, 2.0, 3.0, 4.0});
    auto end = after_s(a.seconds);
    int k = 0;
    while (Clock::now() < end) {
        auto now = std::chrono::system_clock::now().time_since_epoch();
        int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
        msg.header().stamp().sec(static_cast<int32_t>(ns / 1000000000));
        msg.header().stamp().nanosec(static_cast<uint32_t>(ns % 1000000000));
        w->write(&msg);
        ++k;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::fprintf(stderr, "Fast DDS published %d joint states\n", k);
    return 0;
}

// ---- subscribe: joint states from ajar's sim-driver, checked as the Cyclone script does ------

static int subscribe(const Args& a) {
    Node node(a.domain, a.socket_buffer);
    DataReader* r = node.reader("rt/stretch/joint_states", new sm::JointState_PubSubType(),
                                JOINT_STATE_QOS);
    auto deadline = after_s(a.timeout);
    int got = 0;
    double lift = NAN;
    size_t joints = 0;
    while (got < a.count && seconds_left(deadline) > 0) {
        if (!r->wait_for_unread_message(wait_slice(deadline))) continue;
        sm::JointState_ s;
        SampleInfo info;
        while (got < a.count && r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            const auto& names = s.name();
            const auto& pos = s.position();
            size_t k = 0;
            while (k < names.size() && names[k] != "joint_lift") ++k;
            if (k == names.size() || pos.size() != names.size()) {
                std::fprintf(stderr, "Fast DDS: malformed joint state from ajar (%zu names, "
                                     "%zu positions)\n", names.size(), pos.size());
                return 1;
            }
            for (double p : pos) {
                if (!std::isfinite(p)) {
                    std::fprintf(stderr, "Fast DDS: non-finite position from ajar\n");
                    return 1;
                }
            }
            lift = pos[k];
            if (!(lift >= 0.0 && lift <= 1.1)) {
                std::fprintf(stderr, "Fast DDS: joint_lift %f outside the Stretch's range\n",
                             lift);
                return 1;
            }
            joints = names.size();
            ++got;
        }
    }
    if (got < a.count) {
        std::fprintf(stderr, "Fast DDS: only %d of %d joint states from ajar within %.0f s\n",
                     got, a.count, a.timeout);
        return 1;
    }
    std::printf("Fast DDS read %d joint states from ajar (%zu joints, joint_lift %.3f m)\n",
                got, joints, lift);
    return 0;
}

// ---- services, as rmw_fastrtps_cpp calls them --------------------------------------------------

template <typename Req, typename Resp>
struct ServiceClient {
    DataWriter* requests;
    DataReader* replies;
    std::string name;
    SequenceNumber_t last_sent;
    // Whom the last reply's related sample identity named: "reply reader" or "request writer".
    std::string answered_to;

    ServiceClient(Node& node, const std::string& service, TopicDataType* req_type,
                  TopicDataType* resp_type)
        : name(service) {
        requests = node.writer("rq" + service + "Request", req_type, SERVICE_QOS);
        replies = node.reader("rr" + service + "Reply", resp_type, SERVICE_QOS);
    }

    // Both halves matched with the server (rmw's service_is_available).
    bool wait_for_server(Clock::time_point deadline) {
        while (seconds_left(deadline) > 0) {
            PublicationMatchedStatus p;
            SubscriptionMatchedStatus s;
            requests->get_publication_matched_status(p);
            replies->get_subscription_matched_status(s);
            if (p.current_count > 0 && s.current_count > 0) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        std::fprintf(stderr, "Fast DDS: the service %s was not discovered\n", name.c_str());
        return false;
    }

    // The request with its reply reader's GUID as the related sample identity's writer GUID
    // (sequence number unknown), as rmw_fastrtps_shared_cpp's __rmw_send_request does.
    bool send(Req& request) {
        WriteParams params;
        params.related_sample_identity().writer_guid() = replies->guid();
        if (!requests->write(&request, params)) return false;
        last_sent = params.sample_identity().sequence_number();
        return true;
    }

    // The reply to the last request: its related sample identity must name the last request
    // (its sequence number) and this client (the reply reader's GUID or the request writer's).
    bool receive(Resp& reply, Clock::time_point deadline) {
        while (seconds_left(deadline) > 0) {
            if (!replies->wait_for_unread_message(wait_slice(deadline))) continue;
            SampleInfo info;
            while (replies->take_next_sample(&reply, &info) == ReturnCode_t::RETCODE_OK) {
                if (!info.valid_data) continue;
                const auto& related = info.related_sample_identity;
                bool ours = related.writer_guid() == replies->guid() ||
                            related.writer_guid() == requests->guid();
                if (ours && related.sequence_number() == last_sent) {
                    answered_to = related.writer_guid() == replies->guid() ? "reply reader"
                                                                           : "request writer";
                    return true;
                }
                std::fprintf(stderr, "Fast DDS: a reply on %s for another request (seq %d/%u,"
                                     " ours: %s)\n", name.c_str(),
                             related.sequence_number().high, related.sequence_number().low,
                             ours ? "yes" : "no");
            }
        }
        return false;
    }

    // Sends the request (again every second, as a request that overtook discovery is lost)
    // until a reply to it comes or the deadline passes.
    bool call(Req& request, Resp& reply, Clock::time_point deadline) {
        if (!wait_for_server(deadline)) return false;
        while (seconds_left(deadline) > 0) {
            if (!send(request)) {
                std::fprintf(stderr, "Fast DDS: writing the request to %s failed\n",
                             name.c_str());
                return false;
            }
            auto retry = std::min(deadline, Clock::now() + std::chrono::seconds(1));
            if (receive(reply, retry)) return true;
        }
        std::fprintf(stderr, "Fast DDS: no reply from %s\n", name.c_str());
        return false;
    }
};

static int trigger(const Args& a) {
    Node node(a.domain, a.socket_buffer);
    auto deadline = after_s(a.timeout);
    ServiceClient<ss::Trigger_Request_, ss::Trigger_Response_> client(
        node, a.service, new ss::Trigger_Request_PubSubType(),
        new ss::Trigger_Response_PubSubType());
    ss::Trigger_Request_ request;
    ss::Trigger_Response_ reply;
    if (!client.call(request, reply, deadline)) return 1;
    if (!reply.success()) {
        std::fprintf(stderr, "Fast DDS: %s answered success=false: %s\n", a.service.c_str(),
                     reply.message().c_str());
        return 1;
    }
    std::printf("Fast DDS called %s on ajar: success=true, \"%s\" (the reply names our %s's "
                "GUID and the request's sequence number %u)\n", a.service.c_str(),
                reply.message().c_str(), client.answered_to.c_str(), client.last_sent.low);
    return 0;
}

// ---- image: one colour frame (about 900 kB: fragmented) ---------------------------------------

static int image(const Args& a) {
    Node node(a.domain, a.socket_buffer);
    DataReader* r = node.reader("rt/camera/color/image_raw", new sm::Image_PubSubType(),
                                CAMERA_QOS);
    auto deadline = after_s(a.timeout);
    while (seconds_left(deadline) > 0) {
        if (!r->wait_for_unread_message(wait_slice(deadline))) continue;
        sm::Image_ img;
        SampleInfo info;
        if (r->take_next_sample(&img, &info) != ReturnCode_t::RETCODE_OK || !info.valid_data)
            continue;
        const size_t want = size_t(a.width) * 3 * a.height;
        if (img.width() != a.width || img.height() != a.height || img.encoding() != "rgb8" ||
            img.step() != 3 * a.width || img.data().size() != want || img.is_bigendian() != 0) {
            std::fprintf(stderr, "Fast DDS: image %ux%u %s step %u, %zu bytes, bigendian %u; "
                                 "wanted %ux%u rgb8 step %u, %zu bytes\n",
                         img.width(), img.height(), img.encoding().c_str(), img.step(),
                         img.data().size(), unsigned(img.is_bigendian()), a.width, a.height,
                         3 * a.width, want);
            return 1;
        }
        uint64_t sum = 0;
        for (uint8_t v : img.data()) sum += v;
        std::printf("Fast DDS read a %ux%u rgb8 image from ajar (step %u, %zu bytes, mean "
                    "level %.1f, frame %s)\n", img.width(), img.height(), img.step(),
                    img.data().size(), double(sum) / double(want),
                    img.header().frame_id().c_str());
        if (sum == 0) {
            std::fprintf(stderr, "Fast DDS: the image is all black\n");
            return 1;
        }
        return 0;
    }
    std::fprintf(stderr, "Fast DDS: no image from ajar within %.0f s\n", a.timeout);
    return 1;
}

// ---- publish-image: a diagnostic, not a check: Fast DDS sending what the sim-driver sends ------
// (a WxH rgb8 frame every 100 ms, keep last 2), to compare a Fast DDS reader's reception of
// ajar's images with its reception of Fast DDS's own.

static int publish_image(const Args& a) {
    Node node(a.domain, a.socket_buffer);
    DataWriter* w = node.writer("rt/camera/color/image_raw", new sm::Image_PubSubType(),
                                CAMERA_QOS);
    sm::Image_ img;
    img.header().frame_id("camera_color_optical_frame");
    img.width(a.width);
    img.height(a.height);
    img.encoding("rgb8");
    img.step(3 * a.width);
    img.data(std::vector<uint8_t>(size_t(3) * a.width * a.height, 170));
    auto end = after_s(a.seconds);
    int k = 0;
    while (Clock::now() < end) {
        w->write(&img);
        ++k;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::fprintf(stderr, "Fast DDS published %d images\n", k);
    return 0;
}

// ---- action: FollowJointTrajectory's send_goal and get_result services ------------------------

// The position of `joint` in the newest joint state heard within `listen` seconds (at least one
// state; NAN when none came before the deadline).
static double joint_position(DataReader* r, const std::string& joint,
                             Clock::time_point deadline, double listen) {
    double value = NAN;
    auto until = after_s(listen);
    while (seconds_left(deadline) > 0 && (std::isnan(value) || Clock::now() < until)) {
        if (!r->wait_for_unread_message(wait_slice(deadline, 0.05))) continue;
        sm::JointState_ s;
        SampleInfo info;
        while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            for (size_t k = 0; k < s.name().size() && k < s.position().size(); ++k) {
                if (s.name()[k] == joint) value = s.position()[k];
            }
        }
    }
    return value;
}

static int action(const Args& a) {
    Node node(a.domain, a.socket_buffer);
    auto deadline = after_s(a.timeout);
    const std::string joint = "joint_head_pan";
    DataReader* states = node.reader("rt/stretch/joint_states", new sm::JointState_PubSubType(),
                                     JOINT_STATE_QOS);
    const std::string action = "/stretch_controller/follow_joint_trajectory/_action/";
    ServiceClient<ca::FollowJointTrajectory_SendGoal_Request_,
                  ca::FollowJointTrajectory_SendGoal_Response_>
        send_goal(node, action + "send_goal",
                  new ca::FollowJointTrajectory_SendGoal_Request_PubSubType(),
                  new ca::FollowJointTrajectory_SendGoal_Response_PubSubType());
    ServiceClient<ca::FollowJointTrajectory_GetResult_Request_,
                  ca::FollowJointTrajectory_GetResult_Response_>
        get_result(node, action + "get_result",
                   new ca::FollowJointTrajectory_GetResult_Request_PubSubType(),
                   new ca::FollowJointTrajectory_GetResult_Response_PubSubType());
    double start = joint_position(states, joint, deadline, 0.2);
    if (std::isnan(start)) {
        std::fprintf(stderr, "Fast DDS: no %s in ajar's joint states\n", joint.c_str());
        return 1;
    }
    const double target = start > 0.0 ? start - 0.2 : start + 0.2;

    ca::FollowJointTrajectory_SendGoal_Request_ goal;
    std::mt19937_64 rng(std::random_device{}());
    for (auto& b : goal.goal_id().uuid()) b = static_cast<uint8_t>(rng());
    auto& t = goal.goal().trajectory();
    t.joint_names({joint});
    trajectory_msgs::msg::dds_::JointTrajectoryPoint_ point;
    point.positions({target});
    point.time_from_start().sec(0);
    t.points({point});
    goal.goal().goal_time_tolerance().sec(10);
    ca::FollowJointTrajectory_SendGoal_Response_ accepted;
    // Sent once: a goal moves the robot (the client waits for the server's discovery first).
    if (!send_goal.wait_for_server(deadline) || !send_goal.send(goal) ||
        !send_goal.receive(accepted, deadline)) {
        std::fprintf(stderr, "Fast DDS: no answer to the FollowJointTrajectory goal\n");
        return 1;
    }
    if (!accepted.accepted()) {
        std::fprintf(stderr, "Fast DDS: ajar refused the FollowJointTrajectory goal\n");
        return 1;
    }
    ca::FollowJointTrajectory_GetResult_Request_ ask;
    ask.goal_id(goal.goal_id());
    ca::FollowJointTrajectory_GetResult_Response_ result;
    if (!get_result.call(ask, result, deadline)) return 1;
    const int8_t status = static_cast<int8_t>(result.status());
    if (status != 4 /* action_msgs/GoalStatus STATUS_SUCCEEDED */ ||
        result.result().error_code() != 0) {
        std::fprintf(stderr, "Fast DDS: the goal ended with status %d, error_code %d: %s\n",
                     int(status), result.result().error_code(),
                     result.result().error_string().c_str());
        return 1;
    }
    // stretch_driver reports success once the joint is within its goal tolerance (head pan
    // 0.15 rad), and the head goes on to its target: read the joint for up to 3 s until it is
    // there.
    double now = NAN;
    auto settled_by = after_s(3.0);
    while (Clock::now() < settled_by && !(std::fabs(now - target) < 0.02)) {
        now = joint_position(states, joint, deadline, 0.1);
    }
    if (!(std::fabs(now - target) < 0.02)) {
        std::fprintf(stderr, "Fast DDS: %s is at %.4f after the goal, not %.4f\n",
                     joint.c_str(), now, target);
        return 1;
    }
    std::printf("Fast DDS ran a FollowJointTrajectory goal on ajar: %s %.3f -> %.3f rad, "
                "accepted, status SUCCEEDED, error_code 0\n", joint.c_str(), start, now);
    return 0;
}

int main(int argc, char** argv) {
    Args a = parse(argc, argv);
    if (a.mode == "publish") return publish(a);
    if (a.mode == "subscribe") return subscribe(a);
    if (a.mode == "trigger") return trigger(a);
    if (a.mode == "image") return image(a);
    if (a.mode == "action") return action(a);
    if (a.mode == "publish-image") return publish_image(a);
    fail_usage(("unknown mode " + a.mode).c_str());
}
