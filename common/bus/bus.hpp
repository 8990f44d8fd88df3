#pragma once
// The typed bus API every service uses: Publisher<T>, Subscriber<T> (callback or polling),
// Client<Req, Rep> / Server<Req, Rep> (request/reply with correlation ids and timeouts).
// T is a message class generated from idl/ (see messages.hpp). Messages are encoded here, to
// CDR, by the same code for both vendors: written straight into the vendor's payload
// (CdrEncoder) and decoded straight from it (the Subscriber's sink), one copy per hop like
// the vendors' own generated type support. The backend (Fast DDS or Cyclone DDS) moves them.
//
//   ece::bus::ParticipantOptions options;
//   options.name = "perception";
//   auto p = ece::bus::createParticipant(options);
//   ece::bus::Publisher<ece::msg::EceGraph> pub(*p, ece::bus::topics::kEceGraph);
//   ece::bus::Subscriber<ece::msg::PointCloud> sub(*p, ece::bus::topics::kPoints,
//       [](ece::msg::PointCloud&& cloud) { ... });

#include "common/bus/cdr.hpp"
#include "common/bus/messages.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/topics.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

namespace ece::bus {

// A type may travel under another registered name when its layout is identical: our
// PointCloud has PointCloud2's layout, so it reads a ROS 2 driver's topic.
template <class T>
bool wireCompatible(std::string_view type_name) {
  if (type_name == kMessageName<T>) return true;
  if constexpr (std::is_same_v<T, ece::msg::PointCloud>) {
    return type_name == kMessageName<sensor_msgs::msg::dds_::PointCloud2_>;
  }
  return false;
}

template <class T>
void checkWireType(const TopicSpec& spec) {
  if (!wireCompatible<T>(spec.type)) {
    throw std::logic_error("topic '" + std::string(spec.name) + "' carries '" + std::string(spec.type) + "', not '" +
                           kMessageName<T> + "'");
  }
}

bool waitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

// Structural check of received bytes against the IDL before the generated decoder sees them
// (that decoder allocates a sequence before checking its length against the sample size).
// Returns "" or the reason.
std::string checkWire(std::string_view type_name, const std::uint8_t* data, std::size_t size);

ece::msg::Time timeNow();

template <class T>
class Publisher {
 public:
  Publisher(Participant& participant, const TopicSpec& spec) : topic_(spec.name) {
    checkWireType<T>(spec);
    writer_ = participant.createWriter(std::string(spec.name), std::string(spec.type), qosFor(spec.qos));
  }
  bool publish(const T& msg) { return writer_->write(CdrEncoder<T>(msg)); }
  // Bytes from toCdr<T>() (a message serialized once and sent several times).
  bool publishSerialized(const std::vector<std::uint8_t>& cdr) { return writer_->write(cdr.data(), cdr.size()); }
  std::size_t matchedSubscribers() const { return writer_->matchedReaders(); }
  bool waitForSubscribers(std::size_t n, std::chrono::milliseconds timeout) const {
    return waitUntil([&] { return writer_->matchedReaders() >= n; }, timeout);
  }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  std::unique_ptr<RawWriter> writer_;
};

template <class T>
class Subscriber {
 public:
  using Callback = std::function<void(T&&)>;
  using ErrorCallback = std::function<void(const std::string&)>;

  // With a callback, samples are delivered on a vendor thread; without one they queue for
  // take(). Samples that do not decode are dropped and reported to on_error.
  Subscriber(Participant& participant, const TopicSpec& spec, Callback on_sample = {}, ErrorCallback on_error = {})
      : state_(std::make_shared<State>()) {
    checkWireType<T>(spec);
    const Qos qos = qosFor(spec.qos);
    state_->topic = std::string(spec.name);
    state_->on_sample = std::move(on_sample);
    state_->on_error = std::move(on_error);
    // Polling queue bound: the history depth, or a large cap for keep-all topics.
    state_->max_queue = qos.history == History::kKeepAll ? 10000 : static_cast<std::size_t>(qos.depth);
    reader_ = participant.createReader(state_->topic, std::string(spec.type), qos,
                                       std::make_unique<Sink>(std::weak_ptr<State>(state_)));
  }
  ~Subscriber() { reader_.reset(); }  // stop callbacks before the state goes

  std::optional<T> take() {
    std::lock_guard lock(state_->mutex);
    if (state_->queue.empty()) return std::nullopt;
    T v = std::move(state_->queue.front());
    state_->queue.pop_front();
    return v;
  }
  std::optional<T> takeFor(std::chrono::milliseconds timeout) {
    std::unique_lock lock(state_->mutex);
    if (!state_->cv.wait_for(lock, timeout, [&] { return !state_->queue.empty(); })) return std::nullopt;
    T v = std::move(state_->queue.front());
    state_->queue.pop_front();
    return v;
  }
  std::size_t matchedPublishers() const { return reader_->matchedWriters(); }
  bool waitForPublishers(std::size_t n, std::chrono::milliseconds timeout) const {
    return waitUntil([&] { return reader_->matchedWriters() >= n; }, timeout);
  }
  std::uint64_t received() const { return state_->received.load(); }
  std::uint64_t rejected() const { return state_->rejected.load(); }

 private:
  struct State {
    std::string topic;
    Callback on_sample;
    ErrorCallback on_error;
    std::size_t max_queue = 1;
    std::mutex mutex;
    std::condition_variable cv;
    std::deque<T> queue;
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> rejected{0};

    void reject(const std::string& err) {
      ++rejected;
      if (on_error) on_error(topic + ": " + err);
    }
    void deliver(T&& msg) {
      ++received;
      if (on_sample) {
        on_sample(std::move(msg));
        return;
      }
      {
        std::lock_guard lock(mutex);
        if (queue.size() >= max_queue) queue.pop_front();
        queue.push_back(std::move(msg));
      }
      cv.notify_all();
    }
  };
  // Decodes from the vendor's bytes while they are lent (checked against the IDL first),
  // and hands the message over once the backend says the sample is delivered.
  class Sink final : public SampleSink {
   public:
    explicit Sink(std::weak_ptr<State> state) : state_(std::move(state)) {}
    void decode(const std::uint8_t* data, std::size_t size) override {
      msg_ = T();
      error_ = checkWire(kMessageName<T>, data, size);
      if (error_.empty()) error_ = fromCdr(data, size, msg_);
      pending_ = true;
    }
    void deliver(const SampleSource&) override {
      if (!pending_) return;
      pending_ = false;
      auto st = state_.lock();
      if (!st) return;
      if (error_.empty())
        st->deliver(std::move(msg_));
      else
        st->reject(error_);
    }

   private:
    std::weak_ptr<State> state_;
    T msg_;
    std::string error_;
    bool pending_ = false;
  };
  std::shared_ptr<State> state_;
  std::unique_ptr<RawReader> reader_;
};

std::string uniqueClientId(const std::string& name);

// Request/reply over a pair of topics. Req and Rep carry an ece::msg::RequestId `request`
// field: the client fills it, the server copies it into the reply.
template <class Req, class Rep>
class Client {
 public:
  Client(Participant& participant, const TopicSpec& request_topic, const TopicSpec& reply_topic,
         const std::string& name = "client")
      : id_(uniqueClientId(name)),
        replies_topic_(reply_topic.name),
        state_(std::make_shared<State>()),
        requests_(participant, request_topic),
        replies_(participant, reply_topic, [st = std::weak_ptr<State>(state_), id = id_](Rep&& rep) {
          auto s = st.lock();
          if (!s || rep.request().client_id() != id) return;  // another client's reply
          {
            std::lock_guard lock(s->mutex);
            const std::uint64_t seq = rep.request().sequence_number();
            if (!s->pending.count(seq)) return;  // a duplicate of a reply already taken
            s->replies[seq] = std::move(rep);
          }
          s->cv.notify_all();
        }) {}

  // Both directions matched: a request sent now reaches a server whose reply can reach us.
  // `cancel` (polled) ends the wait early.
  bool waitForServer(std::chrono::milliseconds timeout, const std::function<bool()>& cancel = {}) const {
    return waitUntil(
               [&] {
                 return (requests_.matchedSubscribers() > 0 && replies_.matchedPublishers() > 0) ||
                        (cancel && cancel());
               },
               timeout) &&
           !(cancel && cancel());
  }

  // Sends the request and waits for its reply. nullopt on timeout, or when `cancel` (polled
  // every 50 ms) turns true; error says which.
  //
  // Matching is not symmetric: our writer can see the server's reader before that reader
  // has seen our writer, and a volatile reader that matches late never gets what was sent
  // before (measured: Fast DDS client -> Cyclone server lost the first request about once
  // in fifty runs). So the request is resent, with the same id, after 200 ms, 400 ms, ...
  // (at most every 2 s) until a reply arrives; the server answers each id once and
  // repeats its cached reply to duplicates.
  std::optional<Rep> call(Req request, std::chrono::milliseconds timeout, std::string* error = nullptr,
                          const std::function<bool()>& cancel = {}) {
    using clock = std::chrono::steady_clock;
    constexpr std::chrono::milliseconds kPoll(50);
    const auto deadline = clock::now() + timeout;
    const std::uint64_t seq = ++sequence_;
    request.request().client_id(id_);
    request.request().sequence_number(seq);
    std::unique_lock lock(state_->mutex);
    state_->pending.insert(seq);
    const auto give_up = [&](const std::string& why) {
      state_->pending.erase(seq);
      state_->replies.erase(seq);
      if (error) *error = why;
      return std::nullopt;
    };
    const auto arrived = [&] { return state_->replies.count(seq) > 0; };
    std::chrono::milliseconds resend_after(200);
    for (;;) {
      lock.unlock();
      const bool written = requests_.publish(request);
      lock.lock();
      if (!written) return give_up("request could not be written on '" + requests_.topic() + "'");
      const auto resend_at = std::min(deadline, clock::now() + resend_after);
      while (!arrived() && clock::now() < resend_at) {
        state_->cv.wait_until(lock, cancel ? std::min(resend_at, clock::now() + kPoll) : resend_at, arrived);
        if (!arrived() && cancel && cancel()) return give_up("cancelled");
      }
      if (arrived()) break;
      if (clock::now() >= deadline) {
        return give_up("no reply within " + std::to_string(timeout.count()) + " ms on '" + replies_topic_ + "'");
      }
      resend_after = std::min(resend_after * 2, std::chrono::milliseconds(2000));
    }
    Rep rep = std::move(state_->replies[seq]);
    state_->replies.erase(seq);
    state_->pending.erase(seq);
    return rep;
  }
  const std::string& id() const { return id_; }

 private:
  struct State {
    std::mutex mutex;
    std::condition_variable cv;
    std::set<std::uint64_t> pending;  // calls still waiting
    std::map<std::uint64_t, Rep> replies;
  };
  std::string id_;
  std::string replies_topic_;
  std::shared_ptr<State> state_;
  std::atomic<std::uint64_t> sequence_{0};
  Publisher<Req> requests_;
  Subscriber<Rep> replies_;
};

// Limits of a Server's memory: what one reply and the cache of answered requests may hold.
struct ServerOptions {
  // A serialized reply larger than this is replaced by a failure reply naming the sizes
  // (a reply is kept in the writer's keep-all history until every reader acknowledged it).
  std::size_t max_reply_bytes = std::size_t{64} << 20;
  // Replies kept to answer resends: at most this many, and at most this many bytes (the
  // newest reply is always kept, so a resend of it never runs the handler twice).
  std::size_t cache_entries = 64;
  std::size_t cache_bytes = std::size_t{64} << 20;
  // A resend repeats the cached reply at most this often per request, and at most
  // max_repeats times: a client resending a large reply faster than it drains must not
  // stack copies of it in the writer's history.
  std::chrono::milliseconds repeat_interval{500};
  int max_repeats = 8;
};

// Serves requests one at a time on its own thread (handlers may take seconds, e.g. planning,
// and must not block the vendor's listener thread).
template <class Req, class Rep>
class Server {
 public:
  using Handler = std::function<Rep(const Req&)>;
  using ErrorCallback = typename Subscriber<Req>::ErrorCallback;

  // on_error hears about requests that do not decode (they get no reply: there is no
  // request id to answer to).
  Server(Participant& participant, const TopicSpec& request_topic, const TopicSpec& reply_topic, Handler handler,
         ErrorCallback on_error = {}, ServerOptions options = {})
      : handler_(std::move(handler)),
        options_(options),
        replies_(participant, reply_topic),
        requests_(participant, request_topic, {}, std::move(on_error)) {
    worker_ = std::thread([this] { run(); });
  }
  ~Server() {
    stop_ = true;
    worker_.join();
  }
  std::uint64_t served() const { return served_.load(); }
  // Replies sent again for resends (not counting the first answer).
  std::uint64_t repeated() const { return repeated_.load(); }
  std::size_t cachedBytes() const { return cached_bytes_.load(); }

 private:
  using Clock = std::chrono::steady_clock;
  using Key = std::pair<std::string, std::uint64_t>;
  struct Answer {
    std::shared_ptr<const std::vector<std::uint8_t>> cdr;  // one copy, shared by every repeat
    Clock::time_point sent;
    int repeats = 0;
  };

  void run() {
    while (!stop_) {
      auto req = requests_.takeFor(std::chrono::milliseconds(50));
      if (!req) continue;
      const Key key{req->request().client_id(), req->request().sequence_number()};
      if (auto it = answered_.find(key); it != answered_.end()) {
        repeat(it->second);  // a client resend: our reply may have been lost
        continue;
      }
      Answer answer;
      answer.cdr = std::make_shared<const std::vector<std::uint8_t>>(serializeReply(*req));
      send(*answer.cdr);
      answer.sent = Clock::now();
      ++served_;
      remember(key, std::move(answer));
    }
  }

  std::vector<std::uint8_t> serializeReply(const Req& req) {
    Rep rep;
    try {
      rep = handler_(req);
    } catch (const std::exception& e) {
      rep = failure(std::string("internal error: ") + e.what());
    }
    rep.request(req.request());
    rep.header().stamp(timeNow());
    std::vector<std::uint8_t> cdr = toCdr(rep);
    if (cdr.size() > options_.max_reply_bytes) {
      Rep small = failure("reply of " + std::to_string(cdr.size()) +
                          " bytes exceeds the server's max_reply_bytes = " + std::to_string(options_.max_reply_bytes));
      small.request(req.request());
      small.header().stamp(timeNow());
      cdr = toCdr(small);
    }
    return cdr;
  }
  static Rep failure(const std::string& why) {
    Rep rep;
    if constexpr (requires {
                    rep.error(std::string());
                    rep.success(false);
                  }) {
      rep.success(false);
      rep.error(why);
    }
    return rep;
  }

  void repeat(Answer& answer) {
    const auto now = Clock::now();
    if (answer.repeats >= options_.max_repeats || now - answer.sent < options_.repeat_interval) return;
    send(*answer.cdr);
    answer.sent = now;
    ++answer.repeats;
    ++repeated_;
  }
  void send(const std::vector<std::uint8_t>& cdr) {
    // The client waited until it saw our reply writer, but our writer may not have seen
    // its reader yet, and a volatile reply sent now would be lost. Every client has one
    // request writer and one reply reader, so wait (bounded) until we match at least as
    // many reply readers as request writers.
    waitUntil([&] { return replies_.matchedSubscribers() >= requests_.matchedPublishers(); },
              std::chrono::milliseconds(1000));
    replies_.publishSerialized(cdr);
  }
  void remember(const Key& key, Answer&& answer) {
    cached_bytes_ += answer.cdr->size();
    answered_.emplace(key, std::move(answer));
    order_.push_back(key);
    while (order_.size() > 1 &&
           (order_.size() > options_.cache_entries || cached_bytes_.load() > options_.cache_bytes)) {
      auto it = answered_.find(order_.front());
      cached_bytes_ -= it->second.cdr->size();
      answered_.erase(it);
      order_.pop_front();
    }
  }
  Handler handler_;
  ServerOptions options_;
  Publisher<Rep> replies_;
  Subscriber<Req> requests_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> served_{0};
  std::atomic<std::uint64_t> repeated_{0};
  std::atomic<std::size_t> cached_bytes_{0};
  std::map<Key, Answer> answered_;  // worker thread only
  std::deque<Key> order_;
  std::thread worker_;
};

}  // namespace ece::bus
