// Fast DDS 2.9 backend. One TopicDataType for every type, registered under the IDL's fully
// scoped name: serialize() runs the typed layer's encoder straight into the payload (the
// bytes the Cyclone backend sends too), deserialize() hands the payload to the reader's sink
// while Fast DDS still owns it, so a sample is copied once per hop, as with fastddsgen's own
// type support.

#include "common/bus/participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

namespace ece::bus {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

// What RawType's void* points to: the sample being written, or the reader taking one.
struct Slot {
  const SampleEncoder* encoder = nullptr;
  SampleSink* sink = nullptr;
};

class RawType final : public dds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    // Initial payload size; PREALLOCATED_WITH_REALLOC lets payloads grow past it. Keep it
    // small: with 4 + 4096 a 100 B round trip took 14-25 us longer than with fastddsgen's
    // type support (bus_bench), with 4 + 252 it is within 1-4 % of it.
    m_typeSize = 4 + 252;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto* s = static_cast<Slot*>(data);
    if (!s->encoder) return false;
    const std::size_t n = s->encoder->encode(payload->data, payload->max_size);
    if (n < 4) return false;
    payload->length = static_cast<std::uint32_t>(n);
    // Byte 1 of the encapsulation header: 0 big endian, 1 little endian (CDR_BE/CDR_LE).
    payload->encapsulation = (payload->data[1] & 1) ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    // Always true: a false return drops the sample without its info; the sink reports bytes
    // it cannot decode when the sample is delivered.
    if (auto* sink = static_cast<Slot*>(data)->sink) sink->decode(payload->data, payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    // The pool hands serialize() a payload of at least this size.
    const auto* s = static_cast<Slot*>(data);
    const std::size_t n = s->encoder ? s->encoder->maxSize() : 0;
    return [n] { return static_cast<std::uint32_t>(n); };
  }
  void* createData() override { return new Slot(); }
  void deleteData(void* data) override { delete static_cast<Slot*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

std::string toString(const rtps::GUID_t& g) {
  std::uint8_t b[16];
  std::memcpy(b, g.guidPrefix.value, 12);
  std::memcpy(b + 12, g.entityId.value, 4);
  return ece::bus::guidToString(b);
}

void applyQos(const Qos& q, dds::ReliabilityQosPolicy& rel, dds::DurabilityQosPolicy& dur,
              dds::HistoryQosPolicy& hist) {
  rel.kind = q.reliability == Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  dur.kind =
      q.durability == Durability::kTransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  hist.kind = q.history == History::kKeepAll ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  hist.depth = q.depth;
}

class FastParticipant;

class FastWriter final : public RawWriter {
 public:
  FastWriter(dds::Publisher* pub, dds::DataWriter* w) : pub_(pub), writer_(w) {}
  ~FastWriter() override { pub_->delete_datawriter(writer_); }
  using RawWriter::write;
  bool write(const SampleEncoder& sample) override {
    if (sample.maxSize() < 4 || sample.maxSize() > std::numeric_limits<std::uint32_t>::max()) return false;
    Slot s{&sample, nullptr};
    return writer_->write(&s);
  }
  std::size_t matchedReaders() const override {
    dds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return static_cast<std::size_t>(st.current_count);
  }

 private:
  dds::Publisher* pub_;
  dds::DataWriter* writer_;
};

class ReaderListener final : public dds::DataReaderListener {
 public:
  explicit ReaderListener(std::unique_ptr<SampleSink> sink) : sink_(std::move(sink)) {}
  void on_data_available(dds::DataReader* reader) override {
    // The sink's calls must not overlap (two transports may each call this).
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    Slot slot{nullptr, sink_.get()};
    // take_next_sample decodes the payload into the sink (RawType::deserialize), then
    // returns the info: the source comes second.
    while (reader->take_next_sample(&slot, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      SampleSource source;
      const rtps::GUID_t& writer = info.sample_identity.writer_guid();
      if (writer != rtps::GUID_t::unknown()) {
        const Names& n = names(writer);
        source.writer_guid = n.guid;
        source.vendor = n.vendor;
      }
      source.sequence_number = static_cast<std::int64_t>(info.sample_identity.sequence_number().to64long());
      source.source_timestamp_ns = info.source_timestamp.to_ns();
      sink_->deliver(source);
    }
  }

 private:
  struct Names {
    std::string guid, vendor;
  };
  // Spelled once per writer, not per sample.
  const Names& names(const rtps::GUID_t& g) {
    auto it = names_.find(g);
    if (it != names_.end()) return it->second;
    if (names_.size() >= 256) names_.clear();  // writers come and go in a long run
    return names_
        .emplace(g, Names{toString(g), vendorFromGuidPrefix(g.guidPrefix.value[0], g.guidPrefix.value[1])})
        .first->second;
  }
  std::mutex mutex_;
  std::unique_ptr<SampleSink> sink_;
  std::map<rtps::GUID_t, Names> names_;
};

class FastReader final : public RawReader {
 public:
  FastReader(dds::Subscriber* sub, dds::DataReader* r, std::unique_ptr<ReaderListener> l)
      : sub_(sub), reader_(r), listener_(std::move(l)) {}
  ~FastReader() override {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
  }
  std::size_t matchedWriters() const override {
    dds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return static_cast<std::size_t>(st.current_count);
  }

 private:
  dds::Subscriber* sub_;
  dds::DataReader* reader_;
  std::unique_ptr<ReaderListener> listener_;
};

class DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(dds::DomainParticipant* self, rtps::WriterDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix == self->guid().guidPrefix) return;  // our own endpoint
    update(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(), true,
           info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
               info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER,
           info.info.m_qos.m_reliability.kind, info.info.m_qos.m_durability.kind);
  }
  void on_subscriber_discovery(dds::DomainParticipant* self, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix == self->guid().guidPrefix) return;  // our own endpoint
    update(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(), false,
           info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
               info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER,
           info.info.m_qos.m_reliability.kind, info.info.m_qos.m_durability.kind);
  }
  std::vector<EndpointInfo> snapshot() const {
    std::lock_guard lock(mutex_);
    std::vector<EndpointInfo> out;
    for (const auto& [k, v] : endpoints_) out.push_back(v);
    return out;
  }

 private:
  void update(const rtps::GUID_t& guid, std::string topic, std::string type, bool writer, bool alive,
              dds::ReliabilityQosPolicyKind reliability, dds::DurabilityQosPolicyKind durability) {
    std::string id = toString(guid);
    std::lock_guard lock(mutex_);
    if (!alive) {
      endpoints_.erase(id);
      return;
    }
    endpoints_[id] =
        EndpointInfo{std::move(topic),
                     std::move(type),
                     vendorFromGuidPrefix(guid.guidPrefix.value[0], guid.guidPrefix.value[1]),
                     id,
                     writer,
                     reliability == dds::RELIABLE_RELIABILITY_QOS ? Reliability::kReliable : Reliability::kBestEffort,
                     durability == dds::VOLATILE_DURABILITY_QOS ? Durability::kVolatile : Durability::kTransientLocal};
  }
  mutable std::mutex mutex_;
  std::map<std::string, EndpointInfo> endpoints_;
};

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(const ParticipantOptions& options) {
    domain_ = resolveDomainId(options.domain_id);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pqos = factory->get_default_participant_qos();
    const std::string profile = defaultProfilePath(options, "FASTRTPS_DEFAULT_PROFILES_FILE", "fastdds.xml");
    if (!profile.empty()) {
      loadProfilesOnce(profile);
      if (factory->get_participant_qos_from_profile("ece_participant", pqos) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS profile file '" + profile +
                                 "' has no participant profile 'ece_participant'");
      }
    }
    pqos.name(options.name);
    participant_ =
        factory->create_participant(static_cast<dds::DomainId_t>(domain_), pqos, &discovery_, dds::StatusMask::none());
    if (!participant_)
      throw std::runtime_error("Fast DDS could not create a participant on domain " + std::to_string(domain_));
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw std::runtime_error("Fast DDS could not create publisher/subscriber");
  }

  ~FastParticipant() override {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  const char* vendor() const override { return "fastdds"; }
  int domainId() const override { return domain_; }

  std::unique_ptr<RawWriter> createWriter(const std::string& topic, const std::string& type, const Qos& qos) override {
    std::lock_guard lock(mutex_);
    dds::Topic* t = topicFor(topic, type);
    dds::DataWriterQos wq = publisher_->get_default_datawriter_qos();
    applyQos(qos, wq.reliability(), wq.durability(), wq.history());
    wq.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(2, 0);
    wq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, kHeartbeatPeriodMs * 1000000u);
    wq.representation().m_value = {dds::XCDR_DATA_REPRESENTATION};
    wq.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
    dds::DataWriter* w = publisher_->create_datawriter(t, wq, nullptr, dds::StatusMask::none());
    if (!w) throw std::runtime_error("Fast DDS could not create a writer on '" + topic + "'");
    return std::make_unique<FastWriter>(publisher_, w);
  }

  using Participant::createReader;
  std::unique_ptr<RawReader> createReader(const std::string& topic, const std::string& type, const Qos& qos,
                                          std::unique_ptr<SampleSink> sink) override {
    std::lock_guard lock(mutex_);
    dds::Topic* t = topicFor(topic, type);
    dds::DataReaderQos rq = subscriber_->get_default_datareader_qos();
    applyQos(qos, rq.reliability(), rq.durability(), rq.history());
    rq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    rq.type_consistency().representation.m_value = {dds::XCDR_DATA_REPRESENTATION};
    auto listener = std::make_unique<ReaderListener>(std::move(sink));
    dds::DataReader* r = subscriber_->create_datareader(t, rq, listener.get(), dds::StatusMask::data_available());
    if (!r) throw std::runtime_error("Fast DDS could not create a reader on '" + topic + "'");
    return std::make_unique<FastReader>(subscriber_, r, std::move(listener));
  }

  std::vector<EndpointInfo> discoveredEndpoints() const override { return discovery_.snapshot(); }

 private:
  static void loadProfilesOnce(const std::string& path) {
    static std::mutex m;
    static std::map<std::string, bool> loaded;
    std::lock_guard lock(m);
    if (loaded[path]) return;
    if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS could not load profile file '" + path + "'");
    }
    loaded[path] = true;
  }

  dds::Topic* topicFor(const std::string& topic, const std::string& type) {
    if (auto it = topics_.find(topic); it != topics_.end()) {
      if (it->second->get_type_name() != type) {
        throw std::runtime_error("topic '" + topic + "' already has type '" + it->second->get_type_name() + "', not '" +
                                 type + "'");
      }
      return it->second;
    }
    if (!participant_->find_type(type).empty()) {
      // registered already by another topic of the same type
    } else {
      dds::TypeSupport ts(new RawType(type));
      if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS could not register type '" + type + "'");
      }
    }
    dds::Topic* t = participant_->create_topic(topic, type, dds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("Fast DDS could not create topic '" + topic + "'");
    topics_[topic] = t;
    return t;
  }

  int domain_ = 0;
  DiscoveryListener discovery_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, dds::Topic*> topics_;
};

}  // namespace

std::shared_ptr<Participant> createParticipant(const ParticipantOptions& options) {
  return std::make_shared<FastParticipant>(options);
}

}  // namespace ece::bus
