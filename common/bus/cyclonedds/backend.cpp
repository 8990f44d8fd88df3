// Cyclone DDS 0.10 backend. A custom sertype whose samples are CDR byte strings: the typed
// layer's encoder writes straight into a serdata of ours that goes on the wire unchanged,
// and readers decode straight from the received serdata's bytes (the route ROS 2's Cyclone
// layer takes), so no idlc descriptor is needed at run time and both backends share one
// message representation. The sertype offers no XTypes type information, so endpoints
// match on the type name, as with Fast DDS 2.9.
//
// Cyclone's dds_sample_info_t has no sequence number. A received serdata is built from the
// DATA / DATA_FRAG submessage that carried it (from_ser), whose writerSN we keep; a locally
// delivered one (writer and reader in one process) is our writer's, which counts its writes.

#include "common/bus/participant.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_protocol.h>
#include <dds/ddsi/q_radmin.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace ece::bus {
namespace {

struct RawSerdata : ddsi_serdata {
  std::unique_ptr<unsigned char[]> bytes;  // not value-initialized: every byte is written
  std::size_t size = 0;
  std::int64_t sequence_number = 0;  // the writer's RTPS sequence number; 0 unknown
};

RawSerdata* newSerdata(const ddsi_sertype* type, ddsi_serdata_kind kind, std::size_t size = 0) {
  auto* d = new RawSerdata();
  ddsi_serdata_init(d, type, kind);
  if (size > 0) d->bytes.reset(new unsigned char[size]);
  d->size = size;
  return d;
}

// ---- serdata ops -------------------------------------------------------------------------
bool sdEqkey(const ddsi_serdata*, const ddsi_serdata*) { return true; }  // keyless
uint32_t sdGetSize(const ddsi_serdata* d) { return static_cast<uint32_t>(static_cast<const RawSerdata*>(d)->size); }

ddsi_serdata* sdFromSer(const ddsi_sertype* type, ddsi_serdata_kind kind, const nn_rdata* frag, size_t size) {
  auto* d = newSerdata(type, kind, size);
  // The submessage of the first fragment: Cyclone validated it and turned its writerSN
  // into host byte order in place (q_receive.c, validate_Data / validate_DataFrag).
  if (frag && frag->submsg_zoff != 0) {
    Data_DataFrag_common_t hdr;
    std::memcpy(&hdr, NN_RMSG_PAYLOADOFF(frag->rmsg, NN_RDATA_SUBMSG_OFF(frag)), sizeof hdr);
    d->sequence_number =
        static_cast<std::int64_t>((static_cast<std::uint64_t>(static_cast<std::uint32_t>(hdr.writerSN.high)) << 32) |
                                  hdr.writerSN.low);
  }
  uint32_t off = 0;
  // Fragments may overlap; copy only the bytes each one adds.
  for (; frag; frag = frag->nextfrag) {
    if (frag->maxp1 > off) {
      const unsigned char* payload = NN_RMSG_PAYLOADOFF(frag->rmsg, NN_RDATA_PAYLOAD_OFF(frag));
      std::memcpy(d->bytes.get() + off, payload + (off - frag->min), frag->maxp1 - off);
      off = frag->maxp1;
    }
  }
  return d;
}

ddsi_serdata* sdFromSerIov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                           const ddsrt_iovec_t* iov, size_t size) {
  auto* d = newSerdata(type, kind, size);
  std::size_t off = 0;
  for (ddsrt_msg_iovlen_t i = 0; i < niov && off < size; ++i) {
    const std::size_t n = std::min<std::size_t>(iov[i].iov_len, size - off);
    std::memcpy(d->bytes.get() + off, iov[i].iov_base, n);
    off += n;
  }
  d->size = off;
  return d;
}

ddsi_serdata* sdFromKeyhash(const ddsi_sertype* type, const ddsi_keyhash*) { return newSerdata(type, SDK_KEY); }

// A "sample" of this sertype is a std::vector<unsigned char> holding CDR bytes (only for
// Cyclone's generic paths: our writers build serdata themselves, readers take serdata).
ddsi_serdata* sdFromSample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  if (kind != SDK_DATA) return newSerdata(type, kind);
  const auto& v = *static_cast<const std::vector<unsigned char>*>(sample);
  auto* d = newSerdata(type, kind, v.size());
  if (!v.empty()) std::memcpy(d->bytes.get(), v.data(), v.size());
  return d;
}

void sdToSer(const ddsi_serdata* d, size_t off, size_t sz, void* buf) {
  std::memcpy(buf, static_cast<const RawSerdata*>(d)->bytes.get() + off, sz);
}

ddsi_serdata* sdToSerRef(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  ref->iov_base = static_cast<const RawSerdata*>(d)->bytes.get() + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}

void sdToSerUnref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool sdToSample(const ddsi_serdata* d, void* sample, void**, void*) {
  const auto* r = static_cast<const RawSerdata*>(d);
  static_cast<std::vector<unsigned char>*>(sample)->assign(r->bytes.get(), r->bytes.get() + r->size);
  return true;
}

ddsi_serdata* sdToUntyped(const ddsi_serdata* d) {
  // Untyped serdata carry only the key; keyless types have none.
  auto* u = newSerdata(d->type, SDK_KEY);
  u->type = nullptr;
  return u;
}

bool sdUntypedToSample(const ddsi_sertype*, const ddsi_serdata*, void*, void**, void*) { return true; }
void sdFree(ddsi_serdata* d) { delete static_cast<RawSerdata*>(d); }
size_t sdPrint(const ddsi_sertype*, const ddsi_serdata* d, char* buf, size_t size) {
  return static_cast<size_t>(std::snprintf(buf, size, "<%zu CDR bytes>", static_cast<const RawSerdata*>(d)->size));
}
void sdGetKeyhash(const ddsi_serdata*, ddsi_keyhash* buf, bool) { std::memset(buf, 0, sizeof(*buf)); }

const ddsi_serdata_ops kSerdataOps = [] {
  ddsi_serdata_ops ops{};
  ops.eqkey = sdEqkey;
  ops.get_size = sdGetSize;
  ops.from_ser = sdFromSer;
  ops.from_ser_iov = sdFromSerIov;
  ops.from_keyhash = sdFromKeyhash;
  ops.from_sample = sdFromSample;
  ops.to_ser = sdToSer;
  ops.to_ser_ref = sdToSerRef;
  ops.to_ser_unref = sdToSerUnref;
  ops.to_sample = sdToSample;
  ops.to_untyped = sdToUntyped;
  ops.untyped_to_sample = sdUntypedToSample;
  ops.free = sdFree;
  ops.print = sdPrint;
  ops.get_keyhash = sdGetKeyhash;
  return ops;
}();

// ---- sertype ops -------------------------------------------------------------------------
using Sample = std::vector<unsigned char>;

void stFree(ddsi_sertype* st) {
  ddsi_sertype_fini(st);
  delete st;
}
void stZeroSamples(const ddsi_sertype*, void* samples, size_t count) {
  auto* s = static_cast<Sample*>(samples);
  for (size_t i = 0; i < count; ++i) s[i].clear();
}
void stReallocSamples(void** ptrs, const ddsi_sertype*, void* old, size_t oldcount, size_t count) {
  auto* fresh = new Sample[count];
  auto* prev = static_cast<Sample*>(old);
  for (size_t i = 0; i < std::min(oldcount, count); ++i) fresh[i] = std::move(prev[i]);
  delete[] prev;
  for (size_t i = 0; i < count; ++i) ptrs[i] = &fresh[i];
}
void stFreeSamples(const ddsi_sertype*, void** ptrs, size_t count, dds_free_op_t op) {
  if (count == 0) return;
  auto* s = static_cast<Sample*>(ptrs[0]);
  for (size_t i = 0; i < count; ++i) s[i].clear();
  if (op & DDS_FREE_ALL_BIT) delete[] s;
}
bool stEqual(const ddsi_sertype*, const ddsi_sertype*) { return true; }  // names compared by Cyclone
uint32_t stHash(const ddsi_sertype*) { return 0; }
size_t stSerializedSize(const ddsi_sertype*, const void* sample) { return static_cast<const Sample*>(sample)->size(); }
bool stSerializeInto(const ddsi_sertype*, const void* sample, void* dst, size_t size) {
  const auto* s = static_cast<const Sample*>(sample);
  if (size < s->size()) return false;
  std::memcpy(dst, s->data(), s->size());
  return true;
}

const ddsi_sertype_ops kSertypeOps = [] {
  ddsi_sertype_ops ops{};
  ops.version = ddsi_sertype_v0;
  ops.free = stFree;
  ops.zero_samples = stZeroSamples;
  ops.realloc_samples = stReallocSamples;
  ops.free_samples = stFreeSamples;
  ops.equal = stEqual;
  ops.hash = stHash;
  ops.get_serialized_size = stSerializedSize;
  ops.serialize_into = stSerializeInto;
  return ops;
}();

ddsi_sertype* newSertype(const std::string& type_name) {
  auto* st = new ddsi_sertype();
  ddsi_sertype_init(st, type_name.c_str(), &kSertypeOps, &kSerdataOps, /*topickind_no_key=*/true);
  st->allowed_data_representation = DDS_DATA_REPRESENTATION_FLAG_XCDR1;
  return st;
}

// ---- entities ----------------------------------------------------------------------------
std::string ret(dds_return_t rc) { return dds_strretcode(rc); }

dds_qos_t* makeQos(const Qos& q) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(2));
  dds_qset_durability(
      qos, q.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const dds_history_kind_t hist = q.history == History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  dds_qset_history(qos, hist, q.depth);
  // What a transient-local writer keeps for late joiners is the durability service history
  // (Cyclone's default: keep last 1); make it the writer's own history, as Fast DDS does.
  dds_qset_durability_service(qos, 0, hist, q.depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(qos, 1, rep);
  return qos;
}

class CycloneWriter final : public RawWriter {
 public:
  CycloneWriter(dds_entity_t w, const ddsi_sertype* st) : writer_(w), sertype_(st) {}
  ~CycloneWriter() override { dds_delete(writer_); }
  using RawWriter::write;
  bool write(const SampleEncoder& sample) override {
    const std::size_t max = sample.maxSize();
    if (max < 4 || max > UINT32_MAX) return false;
    auto* d = newSerdata(sertype_, SDK_DATA, max);
    d->size = sample.encode(d->bytes.get(), max);
    if (d->size < 4) {
      ddsi_serdata_unref(d);
      return false;
    }
    d->timestamp.v = dds_time();
    d->statusinfo = 0;
    // Cyclone numbers a writer's accepted samples 1, 2, ... (write_sample_eot) and delivers
    // local readers our serdata itself, so the next number is known here. One write at a
    // time keeps it right.
    std::lock_guard lock(mutex_);
    d->sequence_number = written_ + 1;
    const bool ok = dds_writecdr(writer_, d) == DDS_RETCODE_OK;  // takes ownership of d
    if (ok) ++written_;
    return ok;
  }
  std::size_t matchedReaders() const override {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer_, &st);
    return st.current_count;
  }

 private:
  dds_entity_t writer_;
  const ddsi_sertype* sertype_;
  std::mutex mutex_;
  std::int64_t written_ = 0;
};

class CycloneReader final : public RawReader {
 public:
  CycloneReader(std::unique_ptr<SampleSink> sink, std::string type) : sink_(std::move(sink)), type_(std::move(type)) {}
  ~CycloneReader() override {
    if (reader_ > 0) dds_delete(reader_);
  }
  void attach(dds_entity_t r) { reader_ = r; }
  std::size_t matchedWriters() const override {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(reader_, &st);
    return st.current_count;
  }
  static void onData(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    std::lock_guard lock(self->mutex_);  // the sink's calls must not overlap
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    while (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) == 1) {
      if (info.valid_data) {
        const auto* d = static_cast<const RawSerdata*>(sd);
        RawView v;
        v.data = d->bytes.get();
        v.size = d->size;
        v.type = self->type_;
        v.sequence_number = d->sequence_number;
        v.source_timestamp_ns = info.source_timestamp;
        if (const Names* n = self->names(reader, info.publication_handle)) {
          v.writer_guid = n->guid;
          v.vendor = n->vendor;
        }
        self->sink_->onSample(v);
      }
      ddsi_serdata_unref(sd);
    }
  }

 private:
  struct Names {
    std::string guid, vendor;
  };
  // The writer behind a publication handle, asked once per writer. nullptr when Cyclone no
  // longer knows it (the writer left before its last samples were taken).
  const Names* names(dds_entity_t reader, dds_instance_handle_t writer) {
    if (auto it = names_.find(writer); it != names_.end()) return &it->second;
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, writer);
    if (!e) return nullptr;
    Names n{guidToString(e->key.v), vendorFromGuidPrefix(e->key.v[0], e->key.v[1])};
    dds_builtintopic_free_endpoint(e);
    if (names_.size() >= 256) names_.clear();  // writers come and go in a long run
    return &names_.emplace(writer, std::move(n)).first->second;
  }
  std::unique_ptr<SampleSink> sink_;
  std::string type_;
  std::mutex mutex_;
  std::map<dds_instance_handle_t, Names> names_;
  dds_entity_t reader_ = 0;
};

// Explicitly created domains (with our XML), shared by participants of one process.
std::mutex g_domains_mutex;
std::map<int, std::pair<dds_entity_t, int>> g_domains;  // id -> (domain handle, participants)

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options) {
    domain_ = resolveDomainId(options.domain_id);
    const std::string profile = defaultProfilePath(options, "CYCLONEDDS_URI", "cyclonedds.xml");
    if (!profile.empty()) {
      std::lock_guard lock(g_domains_mutex);
      auto& entry = g_domains[domain_];
      if (entry.second == 0) {
        const std::string uri = "file://" + profile;
        dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain_), uri.c_str());
        if (d < 0) {
          g_domains.erase(domain_);
          throw std::runtime_error("Cyclone DDS could not create domain " + std::to_string(domain_) + " from '" +
                                   profile + "': " + ret(d));
        }
        entry.first = d;
      }
      ++entry.second;
      owns_domain_ = true;
    }
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, options.name.c_str());
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_), qos, nullptr);
    dds_delete_qos(qos);
    if (participant_ < 0) {
      releaseDomain();
      throw std::runtime_error("Cyclone DDS could not create a participant on domain " + std::to_string(domain_) +
                               ": " + ret(participant_));
    }
    dds_get_guid(participant_, &guid_);
    pub_discovery_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    sub_discovery_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  }

  ~CycloneParticipant() override {
    dds_delete(participant_);
    releaseDomain();
  }

  const char* vendor() const override { return "cyclonedds"; }
  int domainId() const override { return domain_; }

  std::unique_ptr<RawWriter> createWriter(const std::string& topic, const std::string& type, const Qos& qos) override {
    std::lock_guard lock(mutex_);
    auto [t, st] = topicFor(topic, type);
    dds_qos_t* q = makeQos(qos);
    dds_entity_t w = dds_create_writer(participant_, t, q, nullptr);
    dds_delete_qos(q);
    if (w < 0) throw std::runtime_error("Cyclone DDS could not create a writer on '" + topic + "': " + ret(w));
    return std::make_unique<CycloneWriter>(w, st);
  }

  using Participant::createReader;
  std::unique_ptr<RawReader> createReader(const std::string& topic, const std::string& type, const Qos& qos,
                                          std::unique_ptr<SampleSink> sink) override {
    std::lock_guard lock(mutex_);
    auto [t, st] = topicFor(topic, type);
    (void)st;
    auto reader = std::make_unique<CycloneReader>(std::move(sink), type);
    dds_qos_t* q = makeQos(qos);
    dds_listener_t* l = dds_create_listener(reader.get());
    dds_lset_data_available(l, &CycloneReader::onData);
    dds_entity_t r = dds_create_reader(participant_, t, q, l);
    dds_delete_listener(l);
    dds_delete_qos(q);
    if (r < 0) throw std::runtime_error("Cyclone DDS could not create a reader on '" + topic + "': " + ret(r));
    reader->attach(r);
    return reader;
  }

  std::vector<EndpointInfo> discoveredEndpoints() const override {
    std::vector<EndpointInfo> out;
    collect(pub_discovery_, true, out);
    collect(sub_discovery_, false, out);
    return out;
  }

 private:
  void collect(dds_entity_t rd, bool writers, std::vector<EndpointInfo>& out) const {
    constexpr int kMax = 256;
    void* samples[kMax] = {nullptr};
    dds_sample_info_t infos[kMax];
    const int n = dds_read(rd, samples, infos, kMax, kMax);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (std::memcmp(e->participant_key.v, guid_.v, 12) == 0) continue;  // our own endpoints
      // Not announced: the DDS defaults (writers reliable, readers best effort; volatile).
      dds_reliability_kind_t reliability = writers ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT;
      dds_duration_t max_blocking = 0;
      dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
      if (e->qos) {
        if (!dds_qget_reliability(e->qos, &reliability, &max_blocking))
          reliability = writers ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT;
        if (!dds_qget_durability(e->qos, &durability)) durability = DDS_DURABILITY_VOLATILE;
      }
      out.push_back(
          EndpointInfo{e->topic_name, e->type_name, vendorFromGuidPrefix(e->key.v[0], e->key.v[1]), guidToString(e->key.v), writers,
                       reliability == DDS_RELIABILITY_RELIABLE ? Reliability::kReliable : Reliability::kBestEffort,
                       durability == DDS_DURABILITY_VOLATILE ? Durability::kVolatile : Durability::kTransientLocal});
    }
    if (n > 0) dds_return_loan(rd, samples, n);
  }

  std::pair<dds_entity_t, const ddsi_sertype*> topicFor(const std::string& topic, const std::string& type) {
    if (auto it = topics_.find(topic); it != topics_.end()) {
      if (it->second.type != type) {
        throw std::runtime_error("topic '" + topic + "' already has type '" + it->second.type + "', not '" + type +
                                 "'");
      }
      return {it->second.topic, it->second.sertype};
    }
    ddsi_sertype* st = newSertype(type);
    dds_entity_t t = dds_create_topic_sertype(participant_, topic.c_str(), &st, nullptr, nullptr, nullptr);
    if (t < 0) {
      // On failure Cyclone leaves the sertype with us.
      ddsi_sertype_free(st);
      throw std::runtime_error("Cyclone DDS could not create topic '" + topic + "' of type '" + type + "': " + ret(t));
    }
    topics_[topic] = TopicEntry{t, st, type};
    return {t, st};
  }

  void releaseDomain() {
    if (!owns_domain_) return;
    std::lock_guard lock(g_domains_mutex);
    auto it = g_domains.find(domain_);
    if (it != g_domains.end() && --it->second.second == 0) {
      dds_delete(it->second.first);
      g_domains.erase(it);
    }
    owns_domain_ = false;
  }

  struct TopicEntry {
    dds_entity_t topic;
    const ddsi_sertype* sertype;
    std::string type;
  };
  int domain_ = 0;
  bool owns_domain_ = false;
  dds_entity_t participant_ = 0;
  dds_guid_t guid_{};
  dds_entity_t pub_discovery_ = 0;
  dds_entity_t sub_discovery_ = 0;
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
};

}  // namespace

std::shared_ptr<Participant> createParticipant(const ParticipantOptions& options) {
  return std::make_shared<CycloneParticipant>(options);
}

}  // namespace ece::bus
