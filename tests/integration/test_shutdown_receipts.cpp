// PeerTable (shutdown_receipts.h): whom a stopping process waits for, checked
// against the protocol's rules written out case by case, and by brute force
// over every combination of one observer's receipt and one writer's frames.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "hil/rig/shutdown_receipts.h"

namespace hil::rig {
namespace {

constexpr std::uint64_t kRig = 0x1234;

hil_idl::RigStatus status(const std::string& name, hil_idl::ProcessState state, const std::string& detail,
                          std::uint64_t rig_id = kRig) {
  hil_idl::RigStatus s;
  s.process(name);
  s.state(state);
  s.detail(detail);
  s.rig_id(rig_id);
  return s;
}

FrameCounts none() { return FrameCounts{}; }

FrameCounts receipts(std::uint64_t value) {
  FrameCounts r;
  r.fill(kNotRead);
  for (const auto& t : kTopics) {
    if (t.data) r[static_cast<std::size_t>(t.topic)] = value;
  }
  return r;
}

hil_idl::RigStatus observer(const std::string& name, const FrameCounts& got, std::uint64_t rig_id = kRig,
                            hil_idl::ProcessState state = hil_idl::PROCESS_RUNNING) {
  hil_idl::RigStatus s = status(name, state, "observer ready", rig_id);
  put_counts(got, s.received_frames());
  return s;
}

std::size_t idx(Topic t) { return static_cast<std::size_t>(t); }

TEST(ShutdownReceipts, AStoppingProcessWaitsOnlyForObserversWithReceipts) {
  PeerTable table(kRig);
  FrameCounts sent = none();
  sent[idx(Topic::plant_state)] = 2000;  // frames 0..1999 written
  // Nobody known yet: nothing to wait for (a rig without observers exits at once).
  EXPECT_TRUE(table.missing_receipts(sent).empty());
  // A loop service and a monitor-like reader (no receipts) are never waited for.
  table.observe(status("force_controller", hil_idl::PROCESS_RUNNING, "ready"));
  table.observe(status("monitor", hil_idl::PROCESS_RUNNING, "observer without receipts"));
  EXPECT_TRUE(table.missing_receipts(sent).empty());
  // An observer that has frames up to 1997: waited for, named with what it has.
  table.observe(observer("collector", receipts(1998)));
  auto m = table.missing_receipts(sent);
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0].observer, "collector");
  EXPECT_EQ(m[0].topic, Topic::plant_state);
  EXPECT_EQ(m[0].received, 1998U);
  EXPECT_EQ(m[0].sent, 2000U);
  // Its newer receipt covers the last frame: done.
  table.observe(observer("collector", receipts(2000)));
  EXPECT_TRUE(table.missing_receipts(sent).empty());
  // More than was sent (another writer's later frames) also covers it.
  table.observe(observer("collector", receipts(5000)));
  EXPECT_TRUE(table.missing_receipts(sent).empty());
}

TEST(ShutdownReceipts, StoppedSafeAndForeignObserversAreNotWaitedFor) {
  FrameCounts sent = none();
  sent[idx(Topic::valve_command)] = 10;
  {
    PeerTable table(kRig);
    table.observe(observer("recorder", receipts(0), kRig, hil_idl::PROCESS_STOPPED));
    table.observe(observer("rec2", receipts(0), kRig, hil_idl::PROCESS_SAFE_STATE));
    table.observe(observer("other_rig_recorder", receipts(0), 0x9999));
    EXPECT_TRUE(table.missing_receipts(sent).empty());
  }
  {
    // A paused or degraded observer still reads: waited for. By hand (id 0)
    // on either side counts as the rig's.
    PeerTable table(kRig);
    table.observe(observer("paused", receipts(0), kRig, hil_idl::PROCESS_PAUSED));
    table.observe(observer("degraded", receipts(0), kRig, hil_idl::PROCESS_DEGRADED));
    table.observe(observer("by_hand", receipts(0), 0));
    EXPECT_EQ(table.missing_receipts(sent).size(), 3U);
    PeerTable by_hand_table(0);
    by_hand_table.observe(observer("any", receipts(0), 0x9999));
    EXPECT_EQ(by_hand_table.missing_receipts(sent).size(), 1U);
  }
  {
    // An observer that stops after its receipt was incomplete is no longer waited for.
    PeerTable table(kRig);
    table.observe(observer("collector", receipts(3)));
    EXPECT_EQ(table.missing_receipts(sent).size(), 1U);
    table.observe(observer("collector", receipts(3), kRig, hil_idl::PROCESS_STOPPED));
    EXPECT_TRUE(table.missing_receipts(sent).empty());
  }
}

TEST(ShutdownReceipts, TopicsNotReadOrNotDataAreNotWaitedFor) {
  PeerTable table(kRig);
  FrameCounts got = receipts(0);
  got[idx(Topic::road_sample)] = kNotRead;  // a recorder without road_sample
  table.observe(observer("recorder", got));
  FrameCounts sent = none();
  sent[idx(Topic::road_sample)] = 100;
  sent[idx(Topic::health)] = 100;  // not a data topic (many writers): never receipted
  EXPECT_TRUE(table.missing_receipts(sent).empty());
  // A short receipt (an older peer) means "not read" for the topics it leaves out.
  hil_idl::RigStatus s = observer("short", got);
  s.received_frames().resize(2);  // sensor_frame, plant_truth only
  table.observe(s);
  sent[idx(Topic::plant_truth)] = 1;
  const auto m = table.missing_receipts(sent);
  ASSERT_EQ(m.size(), 2U);  // recorder and short both lack plant_truth frame 0
  for (const auto& x : m) EXPECT_EQ(x.topic, Topic::plant_truth);
}

TEST(ShutdownReceipts, BruteForceOverReceiptAndSentFrames) {
  // For every (received, sent) pair on every data topic: waited for exactly
  // when something was sent and the receipt is below it.
  for (const auto& t : kTopics) {
    if (!t.data) continue;
    for (std::uint64_t got = 0; got <= 6; ++got) {
      for (std::uint64_t n = 0; n <= 6; ++n) {
        PeerTable table(kRig);
        FrameCounts r = receipts(kNotRead);
        r[idx(t.topic)] = got;
        table.observe(observer("o", r));
        FrameCounts sent = none();
        sent[idx(t.topic)] = n;
        EXPECT_EQ(table.missing_receipts(sent).size(), (n > 0 && got < n) ? 1U : 0U)
            << t.name << " received " << got << " sent " << n;
      }
    }
  }
}

TEST(ShutdownReceipts, AStoppingStatusAsksForReceipts) {
  PeerTable table(kRig);
  EXPECT_FALSE(table.observe(status("ingest", hil_idl::PROCESS_RUNNING, "ready")));
  hil_idl::RigStatus s = status("ingest", hil_idl::PROCESS_STOPPED, "shutdown");
  EXPECT_FALSE(table.observe(s));  // stopped with nothing sent
  FrameCounts sent = none();
  sent[idx(Topic::plant_state)] = 7;
  put_counts(sent, s.sent_frames());
  EXPECT_TRUE(table.observe(s));
  s.rig_id(0x9999);
  EXPECT_FALSE(table.observe(s));  // another launch's process is not ours to answer
}

// Only the readers of participants that published this rig's RigStatus
// count for a writer's start (a foreign reader publishes none; another
// launch's participant is not a member either).
TEST(ShutdownReceipts, OnlyMembersReadersCountForTheStart) {
  PeerTable table(kRig);
  const transport::GuidPrefix collector{1, 2, 3}, foreign{9, 9, 9}, other_launch{7, 7, 7};
  const auto reader = [](const transport::GuidPrefix& p, std::uint8_t entity) {
    transport::Guid g{};
    std::copy(p.begin(), p.end(), g.begin());
    g[15] = entity;
    return g;
  };
  const std::vector<transport::Guid> matched = {reader(collector, 1), reader(foreign, 1), reader(collector, 2),
                                                reader(other_launch, 1)};
  EXPECT_EQ(table.member_readers(matched), 0) << "nobody is known yet";
  table.observe(status("launch", hil_idl::PROCESS_RUNNING, "observer ready"), collector);
  hil_idl::RigStatus theirs = status("launch", hil_idl::PROCESS_RUNNING, "observer ready");
  theirs.rig_id(0x9999);
  table.observe(theirs, other_launch);
  EXPECT_TRUE(table.is_member(collector));
  EXPECT_FALSE(table.is_member(foreign));
  EXPECT_FALSE(table.is_member(other_launch));
  EXPECT_EQ(table.member_readers(matched), 2) << "the collector's two readers, not the foreign or other launch's";
}

TEST(ShutdownReceipts, CommandAcknowledgedByLastCommandSeqOrStop) {
  PeerTable table(kRig);
  const std::vector<std::string> peers{"ingest", "force_controller", "valve_controller"};
  EXPECT_EQ(table.unacknowledged(peers, 3), peers);  // never seen: not acknowledged
  hil_idl::RigStatus s = status("ingest", hil_idl::PROCESS_RUNNING, "ready");
  s.last_command_seq(2);
  table.observe(s);
  s.process("force_controller");
  s.last_command_seq(3);
  table.observe(s);
  s.process("valve_controller");
  s.last_command_seq(0);
  s.state(hil_idl::PROCESS_STOPPED);  // stopped before the command: nothing left to stop
  table.observe(s);
  EXPECT_EQ(table.unacknowledged(peers, 3), std::vector<std::string>{"ingest"});
  s.process("ingest");
  s.state(hil_idl::PROCESS_RUNNING);
  s.last_command_seq(4);
  table.observe(s);
  EXPECT_TRUE(table.unacknowledged(peers, 3).empty());
  // Another rig's process of the same name does not acknowledge for ours.
  PeerTable fresh(kRig);
  s.rig_id(0x9999);
  fresh.observe(s);
  EXPECT_EQ(fresh.unacknowledged({"ingest"}, 3), std::vector<std::string>{"ingest"});
}

std::array<std::uint8_t, 16> guid(std::uint8_t id) {
  std::array<std::uint8_t, 16> g{};
  g[15] = id;
  return g;
}

TEST(ReceiptTracker, AHoleHoldsTheReceiptUntilRepairedOrReportedLost) {
  ReceiptTracker r;
  r.read(Topic::plant_state);
  const auto i = idx(Topic::plant_state);
  EXPECT_EQ(r.receipts()[i], 0U);                    // read, nothing yet
  EXPECT_EQ(r.receipts()[idx(Topic::gains)], kNotRead);  // not read
  r.on_sample(Topic::plant_state, guid(1), 1, 0);
  r.on_sample(Topic::plant_state, guid(1), 2, 1);
  EXPECT_EQ(r.receipts()[i], 2U);
  r.on_sample(Topic::plant_state, guid(1), 4, 3);  // 3 lost in transport, for now
  EXPECT_EQ(r.receipts()[i], 2U) << "frame 2 may still be repaired: the writer must stay";
  r.on_sample(Topic::plant_state, guid(1), 3, 2);  // the repair
  EXPECT_EQ(r.receipts()[i], 4U);
  r.on_sample(Topic::plant_state, guid(1), 6, 5);
  EXPECT_EQ(r.receipts()[i], 4U);
  r.on_lost(Topic::plant_state, 1);  // DDS: seq 5 is gone for good (a GAP)
  EXPECT_EQ(r.receipts()[i], 6U);
}

TEST(ReceiptTracker, LateJoinerAndRestartedWriter) {
  ReceiptTracker r;
  r.read(Topic::valve_command);
  const auto i = idx(Topic::valve_command);
  // A recorder started mid-run: the writer's numbering starts before it.
  r.on_sample(Topic::valve_command, guid(1), 500, 499);
  EXPECT_EQ(r.receipts()[i], 500U);
  r.on_sample(Topic::valve_command, guid(1), 501, 500);
  // The valve controller restarted: a new writer numbered from 1, frames go on.
  r.on_sample(Topic::valve_command, guid(2), 1, 520);
  EXPECT_EQ(r.receipts()[i], 521U);
  r.on_sample(Topic::valve_command, guid(2), 3, 522);
  EXPECT_EQ(r.receipts()[i], 521U);  // its seq 2 is missing
  r.on_sample(Topic::valve_command, guid(2), 2, 521);
  EXPECT_EQ(r.receipts()[i], 523U);
}

TEST(ReceiptTracker, EveryArrivalOrderOfFiveSamples) {
  // Oracle: after each arrival the receipt is 1 + the highest frame (frame =
  // seq - 1) at any moment so far when the arrived sequence numbers had no
  // hole between the lowest and the highest (the tracker cannot know what
  // came before the lowest it saw: a late joiner's start).
  std::array<int, 5> order{1, 2, 3, 4, 5};
  int permutations = 0;
  do {
    ReceiptTracker r;
    r.read(Topic::force_demand);
    std::set<int> arrived;
    std::uint64_t want = 0;
    for (const int seq : order) {
      r.on_sample(Topic::force_demand, guid(7), static_cast<std::uint64_t>(seq), static_cast<std::uint64_t>(seq - 1));
      arrived.insert(seq);
      const int first = *arrived.begin();
      const int last = *arrived.rbegin();
      const bool contiguous = static_cast<int>(arrived.size()) == last - first + 1;
      if (contiguous) want = std::max<std::uint64_t>(want, static_cast<std::uint64_t>(last));
      EXPECT_EQ(r.receipts()[idx(Topic::force_demand)], want);
    }
    ++permutations;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(permutations, 120);
}

// The observer's answering rule, against a model written out here: silent
// until a process asks; then at once on every ask, and on a change of the
// receipts only kMinInterval_ns after the last publication (within the
// answer window, which 6 events of at most 4 ms never leave). Checked over
// every sequence of 6 events (ask / grow / wait 4 ms / nothing).
TEST(ReceiptAnswers, EverySequenceOfAsksGrowthAndTime) {
  enum Event { ask, grow, wait, nothing };
  constexpr int kEvents = 6;
  int sequences = 0;
  for (int code = 0; code < (1 << (2 * kEvents)); ++code) {
    ReceiptAnswers answers;
    FrameCounts receipts{};
    std::int64_t now = 1'000'000'000;
    bool model_wanted = false;
    FrameCounts model_published{};
    std::int64_t model_published_at = 0;
    int receipt_calls_before_wanted = 0;
    for (int k = 0; k < kEvents; ++k) {
      const auto e = static_cast<Event>((code >> (2 * k)) & 3);
      if (e == grow) ++receipts[0];
      if (e == wait) now += 4'000'000;
      const bool asked = e == ask;
      model_wanted = model_wanted || asked;
      const bool expect = asked || (model_wanted && now - model_published_at >= ReceiptAnswers::kMinInterval_ns &&
                                    receipts != model_published);
      const bool got = answers.due(asked, now, [&] {
        if (!model_wanted) ++receipt_calls_before_wanted;
        return receipts;
      });
      ASSERT_EQ(got, expect) << "sequence " << code << ", event " << k;
      if (got) {
        answers.published(receipts, now);
        model_published = receipts;
        model_published_at = now;
      }
    }
    EXPECT_EQ(receipt_calls_before_wanted, 0) << "receipts are read only while processes are stopping";
    ++sequences;
  }
  EXPECT_EQ(sequences, 4096);
}

// A growth 10 ms after the answer to an ask is answered, a growth 4 ms after is not (yet).
TEST(ReceiptAnswers, GrowthIsAnsweredTenMillisecondsApartAtMost) {
  ReceiptAnswers a;
  FrameCounts r{};
  const auto now_r = [&] { return r; };
  EXPECT_FALSE(a.due(false, 0, now_r));
  r[1] = 5;
  EXPECT_FALSE(a.due(false, 50'000'000, now_r)) << "nobody stopping: growth is not news";
  EXPECT_TRUE(a.due(true, 60'000'000, now_r));
  a.published(r, 60'000'000);
  r[1] = 6;
  EXPECT_FALSE(a.due(false, 64'000'000, now_r));
  EXPECT_TRUE(a.due(false, 70'000'000, now_r));
  a.published(r, 70'000'000);
  EXPECT_FALSE(a.due(false, 90'000'000, now_r)) << "unchanged";
  // The answer window ends kAnswerWindow_ns after the last ask: growth is news no more.
  r[1] = 7;
  EXPECT_TRUE(a.due(false, 60'000'000 + ReceiptAnswers::kAnswerWindow_ns - 1, now_r));
  a.published(r, 60'000'000 + ReceiptAnswers::kAnswerWindow_ns - 1);
  r[1] = 8;
  EXPECT_FALSE(a.due(false, 60'000'000 + ReceiptAnswers::kAnswerWindow_ns + 50'000'000, now_r));
  EXPECT_TRUE(a.due(true, 60'000'000 + ReceiptAnswers::kAnswerWindow_ns + 60'000'000, now_r)) << "a new ask";
}

}  // namespace
}  // namespace hil::rig
