#include "firmware/control_task/image/serial_link.h"

#include "firmware/control_task/image/exit_codes.h"
#include "firmware/control_task/mps2.h"
#include "firmware/target/console.h"
#include "firmware/control_task/lockstep_frames.h"

namespace hqpctl::firmware::image {

int SerialLink::begin(const ImageArgs& args) {
  args_ = args;
  if (!stats_.open(args.profile)) return static_cast<int>(ImageExit::kBadArguments);
  mps2::irq_set_priority(mps2::Irq::kUart0Rx, mps2::kPriorityUart);
  mps2::irq_set_priority(mps2::Irq::kUart0Tx, mps2::kPriorityUart);
  mps2::Uart::start();
  mps2::irq_enable(mps2::Irq::kUart0Rx);
  mps2::irq_enable(mps2::Irq::kUart0Tx);
  step_armed_ = true;  // step 0 waits for nothing
  return 0;
}

// The replies and the IMU set are in the receive ring already (the RX interrupt put them there).
void SerialLink::before_step(std::uint32_t) {}

// Frames wait in the transmit ring (as for a busy mailbox) until the step is over: the idle
// context sends them, so the UART's interrupts do not count in the step.
void SerialLink::kick_tx() {}

void SerialLink::after_step(std::uint32_t step, const StepProfile&) {
  outcomes_.put(step, system().loop.report());
  step_done_ = static_cast<std::int64_t>(step);
}

bool SerialLink::queue_frame(const hal::CanFrame& f) {
  char line[hal::kSlcanMaxLine];
  std::size_t n = 0;
  if (hal::slcan_encode(f, line, sizeof(line), &n) != hal::SlcanEncodeStatus::kOk) return false;
  if (kTxBytes - tx_.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i) tx_.push(static_cast<std::uint8_t>(line[i]));
  return true;
}

// Step k's commands, then SYNC(k): the host reads until SYNC.
void SerialLink::send_cycle(std::uint32_t step) {
  hal::CanFrame f;
  while (system().bus.isr_next_tx(f)) {
    if (!queue_frame(f)) ++tx_dropped_;
  }
  if (!queue_frame(make_lockstep_frame(kSyncId, step))) ++tx_dropped_;
  start_tx();
}

// The TX interrupt comes when a byte has left; the first byte of a burst starts the chain.
void SerialLink::start_tx() {
  mps2::disable_interrupts();
  if (!tx_busy_) {
    std::uint8_t b = 0;
    if (tx_.pop(b)) {
      tx_busy_ = true;
      mps2::Uart::write(b);
    }
  }
  mps2::enable_interrupts();
}

void SerialLink::on_tx() {
  mps2::Uart::clear_tx_irq();
  std::uint8_t b = 0;
  if (tx_.pop(b)) {
    mps2::Uart::write(b);
  } else {
    tx_busy_ = false;
  }
}

void SerialLink::on_rx() {
  mps2::Uart::clear_rx_irq();
  while (mps2::Uart::rx_ready()) {
    hal::CanFrame f;
    const hal::SlcanEvent e = decoder_.push(mps2::Uart::read(), f);
    if (e == hal::SlcanEvent::kFrame) {
      std::uint32_t k = 0;
      if (is_lockstep_frame(f, kStepDoneId, &k)) {
        if (k != next_step_) {
          ++out_of_step_;
          broken_ = true;
        }
        ++next_step_;
        step_armed_ = true;
      } else if (!system().bus.isr_on_receive(f)) {
        ++rx_dropped_;
      }
    } else if (e == hal::SlcanEvent::kCommand) {
      // The idle context answers (one producer for the transmit bytes).
      if (decoder_.command_length() == 1 && decoder_.command()[0] == 'C') {
        closed_ = true;
      } else {
        ++other_commands_;
      }
    }
  }
}

void SerialLink::account(std::uint32_t k) {
  stats_.add(k);
  verdict_.observe(k, outcomes_.get(k));
}

bool SerialLink::service() {
  ControlTask<Scalar>& task = system().task;
  for (;;) {
    // The finished step: its statistics, its frames and SYNC.
    if (step_done_ > step_sent_ && !task.step_running()) {
      step_sent_ = step_done_;
      const auto k = static_cast<std::uint32_t>(step_sent_);
      while (checked_ <= k) account(checked_++);
      send_cycle(k);
    }
    if (closed_ || broken_) {
      // An adapter answers the close command with CR.
      if (closed_ && !tx_.push(static_cast<std::uint8_t>(hal::kSlcanEnd))) ++tx_dropped_;
      start_tx();
      return false;
    }
    // The next step once the robot side is done with this one (and the step context is idle,
    // so the tick never finds a step running: in lockstep there is no overrun).
    mps2::disable_interrupts();
    if (step_armed_ && step_sent_ + 1 == static_cast<std::int64_t>(task.steps()) && !task.step_running()) {
      step_armed_ = false;
      mps2::irq_pend(mps2::Irq::kTimer0);
    } else if (args_.pil_wfi && !(step_done_ > step_sent_) && !closed_ && !broken_) {
      mps2::wait_for_interrupt();  // wakes on a pending interrupt with PRIMASK set
    }
    mps2::enable_interrupts();
  }
}

int SerialLink::finish() {
  mps2::irq_disable(mps2::Irq::kUart0Rx);
  stats_.close();
  stats_.print();
  Console out;
  out.text("pil: steps ")
      .unsigned_integer(system().task.steps())
      .text(", frames decoded ")
      .unsigned_integer(decoder_.frames())
      .text(", SLCAN errors ")
      .unsigned_integer(decoder_.errors())
      .text(", out of step ")
      .unsigned_integer(out_of_step_)
      .text(", receive ring full ")
      .unsigned_integer(rx_dropped_)
      .text(", transmit bytes full ")
      .unsigned_integer(tx_dropped_)
      .text(", other commands ")
      .unsigned_integer(other_commands_)
      .newline();
  out.text("pil: running from step ")
      .integer(verdict_.first_running)
      .text(", first step not running cleanly ")
      .integer(verdict_.first_bad);
  if (verdict_.first_bad >= 0) out.text(" (faults ").hex(verdict_.bad_faults).text(")");
  out.newline();
  // Let the close answer leave before the exit (bounded: a stuck UART must not hang the run).
  for (std::uint32_t i = 0; tx_busy_ && i < 1000000u; ++i) {
  }
  if (!closed_ || decoder_.errors() != 0 || out_of_step_ != 0 || rx_dropped_ != 0 || tx_dropped_ != 0 ||
      stats_.lost() != 0) {
    out.text("pil: link FAILED").newline();
    return static_cast<int>(ImageExit::kLink);
  }
  if (verdict_.first_running < 0) return static_cast<int>(ImageExit::kNotRunning);
  if (args_.budget != 0 && stats_.max_total() > args_.budget) return static_cast<int>(ImageExit::kOverBudget);
  out.text("pil: pass").newline();
  return 0;
}

}  // namespace hqpctl::firmware::image
