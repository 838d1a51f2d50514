// Events: declaration, subscription, mailboxes, notifiers, delivery on the subscriber's thread.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "memory_test_util.h"
#include "naokit/memory/memory.h"

using naokit::KeyError;
using naokit::Memory;
using naokit::MemoryError;
using naokit::Value;
using naokit::test::makeMemory;
using naokit::test::messageOf;
using testing::HasSubstr;

TEST(Events, UndeclaredEventsAreErrors) {
  auto m = makeMemory("ev-undeclared");
  EXPECT_EQ(messageOf<KeyError>([&] { m->subscribeToEvent("FallDetected", "Motion", "onFall"); }),
            "subscribeToEvent: module 'Motion' subscribes to undeclared event 'FallDetected'");
  EXPECT_EQ(messageOf<KeyError>([&] { m->raiseEvent("FallDetected", 1); }),
            "raiseEvent: event 'FallDetected' was not declared (declareEvent first)");
  EXPECT_THROW(m->unsubscribeToEvent("FallDetected", "Motion"), KeyError);
  EXPECT_THROW(m->subscribers("FallDetected"), KeyError);
  EXPECT_THROW(m->declareEvent(""), KeyError);
  EXPECT_THROW(m->declareEvent(std::string(200, 'e')), KeyError);
  m->declareEvent("FallDetected");
  EXPECT_THROW(m->subscribeToEvent("FallDetected", "", "onFall"), KeyError);
  EXPECT_THROW(m->subscribeToEvent("FallDetected", "Motion", ""), KeyError);
  EXPECT_EQ(messageOf<KeyError>([&] { m->unsubscribeToEvent("FallDetected", "Motion"); }),
            "unsubscribeToEvent: module 'Motion' is not subscribed to event 'FallDetected'");
}

TEST(Events, RaiseQueuesOneDeliveryPerSubscriberAndStoresTheValue) {
  auto m = makeMemory("ev-raise");
  m->declareEvent("BallSeen");
  m->declareEvent("BallSeen");  // declaring again is harmless
  m->subscribeToEvent("BallSeen", "Behaviour", "onBall");
  m->subscribeToEvent("BallSeen", "Head", "track");
  int woken = 0;
  m->setEventNotifier("Behaviour", [&] { ++woken; });
  m->raiseEvent("BallSeen", Value(Value::List{Value(1.5f), Value(-0.25f)}));
  m->raiseEvent("BallSeen", Value(Value::List{Value(1.0f), Value(0.0f)}));
  EXPECT_EQ(woken, 2);
  EXPECT_EQ(m->getData("BallSeen"), Value(Value::List{Value(1.0f), Value(0.0f)}));
  auto b = m->takeEvents("Behaviour");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].event, "BallSeen");
  EXPECT_EQ(b[0].module, "Behaviour");
  EXPECT_EQ(b[0].method, "onBall");
  EXPECT_EQ(b[0].value, Value(Value::List{Value(1.5f), Value(-0.25f)}));
  EXPECT_LE(b[0].timestamp_us, b[1].timestamp_us);
  EXPECT_TRUE(m->takeEvents("Behaviour").empty());
  auto h = m->takeEvents("Head");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[1].method, "track");
  EXPECT_THAT(m->subscribers("BallSeen"), testing::ElementsAre("Behaviour", "Head"));
  EXPECT_THAT(m->eventList(), testing::ElementsAre("BallSeen"));
  m->unsubscribeToEvent("BallSeen", "Head");
  m->raiseEvent("BallSeen", Value(Value::List{}));
  EXPECT_TRUE(m->takeEvents("Head").empty());
  EXPECT_EQ(m->takeEvents("Behaviour").size(), 1u);
  EXPECT_EQ(woken, 3);
  // Subscribing again replaces the method.
  m->subscribeToEvent("BallSeen", "Behaviour", "onBall2");
  m->raiseEvent("BallSeen", Value(Value::List{}));
  EXPECT_EQ(m->takeEvents("Behaviour").at(0).method, "onBall2");
}

TEST(Events, AnEventMayCarryValuesOfAnyType) {
  auto m = makeMemory("ev-types");
  m->declareEvent("Watchdog/TaskStalled");
  m->raiseEvent("Watchdog/TaskStalled", "vision");
  m->raiseEvent("Watchdog/TaskStalled", 3);
  EXPECT_EQ(m->getData("Watchdog/TaskStalled"), Value(3));
  m->raiseEvent("Watchdog/TaskStalled", std::string(1000, 'x'));
  EXPECT_EQ(m->getData("Watchdog/TaskStalled").asString().size(), 1000u);
  m->raiseEvent("Watchdog/TaskStalled", Value());
  EXPECT_TRUE(m->getData("Watchdog/TaskStalled").isNone());
}

TEST(Events, ANotifierThatThrowsDoesNotBreakTheRaiser) {
  auto m = makeMemory("ev-throw");
  m->declareEvent("E");
  m->subscribeToEvent("E", "Bad", "m");
  m->subscribeToEvent("E", "Good", "m");
  int good = 0;
  m->setEventNotifier("Bad", [] { throw std::runtime_error("notifier broke"); });
  m->setEventNotifier("Good", [&] { ++good; });
  testing::internal::CaptureStderr();
  m->raiseEvent("E", 1);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("notifier broke"));
  EXPECT_EQ(good, 1);
  EXPECT_EQ(m->takeEvents("Bad").size(), 1u);
  m->setEventNotifier("Bad", nullptr);
  m->raiseEvent("E", 2);
  EXPECT_EQ(good, 2);
}

TEST(Events, CallbacksRunOnTheSubscribersThread) {
  auto m = makeMemory("ev-thread");
  m->declareEvent("Tick");
  m->subscribeToEvent("Tick", "Sub", "onTick");
  std::mutex mu;
  std::condition_variable cv;
  bool pending = false;
  m->setEventNotifier("Sub", [&] {
    std::lock_guard<std::mutex> g(mu);
    pending = true;
    cv.notify_one();
  });
  std::thread::id raiser = std::this_thread::get_id(), ranOn;
  std::vector<Value> got;
  std::thread sub([&] {
    while (got.size() < 3) {
      std::unique_lock<std::mutex> l(mu);
      cv.wait(l, [&] { return pending; });
      pending = false;
      l.unlock();
      for (auto& d : m->takeEvents("Sub")) {  // the "method" runs here
        ranOn = std::this_thread::get_id();
        got.push_back(d.value);
      }
    }
  });
  for (int i = 0; i < 3; ++i) m->raiseEvent("Tick", i);
  sub.join();
  EXPECT_NE(ranOn, raiser);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2], Value(2));
}

TEST(Events, AReadOnlyAttachmentCannotRaise) {
  auto m = makeMemory("ev-ro");
  auto ro = Memory::attach(m->instance(), Memory::Access::ReadOnly);
  ro->declareEvent("E");
  EXPECT_THAT(messageOf<MemoryError>([&] { ro->raiseEvent("E", 1); }), HasSubstr("read-only"));
}
