// The frame worker: frames written in order on their own thread, a bounded queue, errors
// handed back to the thread that pushes.
#include "frame_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace staples::render {
namespace {

RgbaImage numbered_frame(FrameWorker& worker, int number) {
    RgbaImage image = worker.acquire();
    image.width = 4;
    image.height = 2;
    image.pixels.assign(32, std::uint8_t(number));
    return image;
}

TEST(FrameWorker, WritesEveryFrameInTheOrderPushed) {
    std::vector<int> seen;
    std::vector<long> indices;
    {
        FrameWorker worker(3, [&](const RgbaImage& image, long index) {
            if (index % 7 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a slow frame
            seen.push_back(image.pixels[0]);
            indices.push_back(index);
        });
        for (int k = 0; k < 60; ++k) worker.push(numbered_frame(worker, k));
        worker.finish();
        EXPECT_EQ(worker.written(), 60);
        EXPECT_LE(worker.deepest_queue(), 3u);
    }
    ASSERT_EQ(seen.size(), 60u);
    for (int k = 0; k < 60; ++k) {
        EXPECT_EQ(seen[k], k);
        EXPECT_EQ(indices[k], k);
    }
}

TEST(FrameWorker, PushWaitsOnlyWhileTheQueueIsFull) {
    std::mutex gate;
    gate.lock();  // the writer blocks on its first frame until the gate opens
    std::atomic<bool> writer_started{false};
    std::atomic<int> written{0};
    FrameWorker worker(2, [&](const RgbaImage&, long) {
        writer_started = true;
        const std::lock_guard lock(gate);
        ++written;
    });
    worker.push(numbered_frame(worker, 0));
    while (!writer_started) std::this_thread::yield();
    // Frame 0 is in the writer's hands; two more fit the queue, so these pushes return.
    worker.push(numbered_frame(worker, 1));
    worker.push(numbered_frame(worker, 2));
    std::atomic<bool> fourth_returned{false};
    std::thread pusher([&] {
        worker.push(numbered_frame(worker, 3));
        fourth_returned = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_FALSE(fourth_returned.load()) << "a push into a full queue returned";
    EXPECT_EQ(written.load(), 0);
    gate.unlock();
    pusher.join();
    EXPECT_TRUE(fourth_returned.load());
    worker.finish();
    EXPECT_EQ(written.load(), 4);
}

TEST(FrameWorker, HandsTheWritersErrorBackAndStops) {
    std::atomic<int> written{0};
    FrameWorker worker(2, [&](const RgbaImage&, long index) {
        if (index == 2) throw std::runtime_error("disk full at frame 2");
        ++written;
    });
    bool threw = false;
    try {
        for (int k = 0; k < 50; ++k) worker.push(numbered_frame(worker, k));
    } catch (const std::runtime_error& error) {
        threw = true;
        EXPECT_STREQ(error.what(), "disk full at frame 2");
    }
    EXPECT_TRUE(threw) << "50 pushes into a queue of 2 behind a failed writer all returned";
    EXPECT_THROW(worker.finish(), std::runtime_error);  // finish() reports it too
    EXPECT_EQ(written.load(), 2);
    EXPECT_NO_THROW(worker.finish());  // once reported, later calls do nothing
}

TEST(FrameWorker, RecyclesTheBuffersOfWrittenFrames) {
    FrameWorker worker(2, [](const RgbaImage&, long) {});
    worker.push(numbered_frame(worker, 1));
    worker.finish();
    const RgbaImage recycled = worker.acquire();
    EXPECT_EQ(recycled.pixels.size(), 32u);
}

}  // namespace
}  // namespace staples::render
