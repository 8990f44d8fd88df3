// One side of bus_bench's ping-pong, for one vendor, in one of two modes:
//   bus  through ece::bus (the typed API services use);
//   raw  straight on the vendor's API with its own generated type support (fastddsgen's
//        PubSubTypes for Fast DDS, idlc's C types for Cyclone DDS): the baseline.
// Both modes use the same QoS (the bus's "command" profile: reliable, volatile, keep all)
// and the same deploy/dds profile.
#include "common/bus/bus.hpp"
#include "common/core/paths.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <condition_variable>
#include <iostream>
#include <mutex>

#if defined(ECE_BENCH_FASTDDS)
#include <ece/msg/BenchPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#else
#include <dds/dds.h>
#include <ece/msg_c/Bench.h>
#endif

using namespace std::chrono_literals;

namespace {

// A link sends a probe on one topic and reports probes arriving on the other.
class Link {
 public:
  virtual ~Link() = default;
  virtual void send(std::uint64_t seq) = 0;
  virtual bool matched() = 0;
  std::function<void(std::uint64_t)> on_probe;
};

class BusLink final : public Link {
 public:
  BusLink(const std::string& out, const std::string& in, std::size_t size) {
    participant_ = ece::bus::createParticipant({});
    const ece::bus::TopicSpec out_spec{out, "ece::msg::BenchPing", ece::bus::QosProfile::kCommand, ""};
    const ece::bus::TopicSpec in_spec{in, "ece::msg::BenchPing", ece::bus::QosProfile::kCommand, ""};
    pub_ = std::make_unique<ece::bus::Publisher<ece::msg::BenchPing>>(*participant_, out_spec);
    sub_ = std::make_unique<ece::bus::Subscriber<ece::msg::BenchPing>>(*participant_, in_spec,
                                                                       [this](ece::msg::BenchPing&& m) {
                                                                         if (on_probe) on_probe(m.sequence_number());
                                                                       });
    msg_.payload().assign(size, 0x5a);
  }
  void send(std::uint64_t seq) override {
    msg_.sequence_number(seq);
    pub_->publish(msg_);
  }
  bool matched() override { return pub_->matchedSubscribers() > 0 && sub_->matchedPublishers() > 0; }

 private:
  std::shared_ptr<ece::bus::Participant> participant_;
  std::unique_ptr<ece::bus::Publisher<ece::msg::BenchPing>> pub_;
  std::unique_ptr<ece::bus::Subscriber<ece::msg::BenchPing>> sub_;
  ece::msg::BenchPing msg_;
};

#if defined(ECE_BENCH_FASTDDS)
namespace fdds = eprosima::fastdds::dds;
class RawLink final : public Link, public fdds::DataReaderListener {
 public:
  RawLink(const std::string& out, const std::string& in, std::size_t size) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    f->load_XML_profiles_file(ece::dataPath("dds/local/fastdds.xml"));
    fdds::DomainParticipantQos pq;
    f->get_participant_qos_from_profile("ece_participant", pq);
    p_ = f->create_participant(static_cast<fdds::DomainId_t>(ece::bus::resolveDomainId(-1)), pq);
    fdds::TypeSupport ts(new ece::msg::BenchPingPubSubType());
    ts.register_type(p_);
    auto* tout = p_->create_topic(out, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* tin = p_->create_topic(in, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* pub = p_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    auto* sub = p_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
    writer_ = pub->create_datawriter(tout, wq);
    fdds::DataReaderQos rq = sub->get_default_datareader_qos();
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    reader_ = sub->create_datareader(tin, rq, this);
    msg_.payload().assign(size, 0x5a);
  }
  ~RawLink() override {
    reader_->set_listener(nullptr);
    p_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }
  void on_data_available(fdds::DataReader* r) override {
    ece::msg::BenchPing m;
    fdds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && on_probe) on_probe(m.sequence_number());
    }
  }
  void send(std::uint64_t seq) override {
    msg_.sequence_number(seq);
    writer_->write(&msg_);
  }
  bool matched() override {
    fdds::PublicationMatchedStatus a;
    fdds::SubscriptionMatchedStatus b;
    writer_->get_publication_matched_status(a);
    reader_->get_subscription_matched_status(b);
    return a.current_count > 0 && b.current_count > 0;
  }

 private:
  fdds::DomainParticipant* p_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  ece::msg::BenchPing msg_;
};
#else
class RawLink final : public Link {
 public:
  RawLink(const std::string& out, const std::string& in, std::size_t size) : payload_(size, 0x5a) {
    const dds_domainid_t d = static_cast<dds_domainid_t>(ece::bus::resolveDomainId(-1));
    const std::string uri = "file://" + ece::dataPath("dds/local/cyclonedds.xml");
    domain_ = dds_create_domain(d, uri.c_str());
    p_ = dds_create_participant(d, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(2));
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1};
    dds_qset_data_representation(q, 1, rep);
    dds_entity_t tout = dds_create_topic(p_, &ece_msg_BenchPing_desc, out.c_str(), nullptr, nullptr);
    dds_entity_t tin = dds_create_topic(p_, &ece_msg_BenchPing_desc, in.c_str(), nullptr, nullptr);
    writer_ = dds_create_writer(p_, tout, q, nullptr);
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, [](dds_entity_t rd, void* arg) {
      auto* self = static_cast<RawLink*>(arg);
      void* ptr = nullptr;
      dds_sample_info_t info;
      while (dds_take(rd, &ptr, &info, 1, 1) == 1) {
        const auto seq = static_cast<ece_msg_BenchPing*>(ptr)->sequence_number;
        const bool valid = info.valid_data;
        dds_return_loan(rd, &ptr, 1);
        ptr = nullptr;
        if (valid && self->on_probe) self->on_probe(seq);
      }
    });
    reader_ = dds_create_reader(p_, tin, q, l);
    dds_delete_listener(l);
    dds_delete_qos(q);
  }
  ~RawLink() override {
    dds_delete(p_);
    dds_delete(domain_);
  }
  void send(std::uint64_t seq) override {
    ece_msg_BenchPing m{};
    m.sequence_number = seq;
    m.payload._buffer = payload_.data();
    m.payload._length = m.payload._maximum = static_cast<uint32_t>(payload_.size());
    m.payload._release = false;
    dds_write(writer_, &m);
  }
  bool matched() override {
    dds_publication_matched_status_t a{};
    dds_subscription_matched_status_t b{};
    dds_get_publication_matched_status(writer_, &a);
    dds_get_subscription_matched_status(reader_, &b);
    return a.current_count > 0 && b.current_count > 0;
  }

 private:
  std::vector<std::uint8_t> payload_;
  dds_entity_t domain_ = 0, p_ = 0, writer_ = 0, reader_ = 0;
};
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bus_bench peer"};
  std::string role, mode = "bus";
  std::size_t size = 100;
  int iterations = 1000;
  app.add_option("role", role)->check(CLI::IsMember({"ping", "pong"}))->required();
  app.add_option("--mode", mode)->check(CLI::IsMember({"bus", "raw"}));
  app.add_option("--size", size);
  app.add_option("--iterations", iterations);
  CLI11_PARSE(app, argc, argv);
  // BenchPing's own fields take 8 (seq) + 4 (length) bytes + 4 header: size is the payload.
  const std::string out = role == "ping" ? "bench/ping" : "bench/pong";
  const std::string in = role == "ping" ? "bench/pong" : "bench/ping";
  std::unique_ptr<Link> link;
  if (mode == "bus")
    link = std::make_unique<BusLink>(out, in, size);
  else
    link = std::make_unique<RawLink>(out, in, size);

  std::mutex m;
  std::condition_variable cv;
  std::uint64_t last = 0;
  std::uint64_t arrivals = 0;  // every probe, resends of the same value included
  link->on_probe = [&](std::uint64_t seq) {
    {
      std::lock_guard lock(m);
      last = seq;
      ++arrivals;
    }
    cv.notify_all();
  };
  if (role == "pong") {
    // Answer from this thread, not from the listener: a reliable write inside a Cyclone
    // listener can wait on acknowledgements that the same receive thread must process.
    // Answer every arrival, a resent probe too: the first answer can be lost, and only a
    // new answer recovers. (Cyclone trace of a failing cyclonedds -> fastdds 1 MiB run: the
    // Cyclone reader, just matched, acknowledged the Fast DDS writer's first sample before
    // its last fragment came and never delivered it; answering only new values left the
    // ping waiting 5 s for nothing, about 1 run in 10.)
    std::uint64_t handled = 0;
    for (;;) {  // killed by bus_bench
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return arrivals != handled; });
      handled = arrivals;
      const std::uint64_t seq = last;
      lock.unlock();
      link->send(seq);
    }
  }
  if (!ece::bus::waitUntil([&] { return link->matched(); }, 20s)) {
    std::cerr << "ping: no pong matched\n";
    return 1;
  }
  std::this_thread::sleep_for(300ms);  // matched is not ready: let the pong's side settle
  std::vector<double> rtt_us;
  const int warmup = std::max(10, iterations / 10);
  for (int i = 1; i <= warmup + iterations; ++i) {
    // A probe sent before the pong's writer has matched us is lost (volatile): resend it.
    auto t0 = std::chrono::steady_clock::now();
    bool answered = false;
    for (int attempt = 0; attempt < 5 && !answered; ++attempt) {
      t0 = std::chrono::steady_clock::now();
      link->send(static_cast<std::uint64_t>(i));
      std::unique_lock lock(m);
      answered = cv.wait_for(lock, 1s, [&] { return last == static_cast<std::uint64_t>(i); });
    }
    if (!answered) {
      std::cerr << "ping: probe " << i << " got no pong in 5 tries\n";
      return 1;
    }
    if (i > warmup)
      rtt_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::cout << "[";
  for (std::size_t k = 0; k < rtt_us.size(); ++k) std::cout << (k ? "," : "") << rtt_us[k];
  std::cout << "]\n";
  return 0;
}
