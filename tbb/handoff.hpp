// Hand-overs between threads that ThreadSanitizer cannot see. Debian's
// libtbb is not instrumented, so the happens-before that oneTBB creates when
// a task starts on another thread (spawn, steal, pipeline token, arena
// enqueue) and when it is joined is invisible to TSan, and every read of data
// the spawning thread wrote would be reported. These calls state the edges:
//
//   publish()      the thread that hands work on, before it starts the tasks
//                  and after it built them: task_group::run(f) writes f into
//                  oneTBB's task object after any publish() before it, so
//                  tasks are built with task_group::defer(f) first
//   begin_task()   first statement of every task body (before it reads its
//                  captures: hence fixed addresses, not an object it would
//                  have to find through them)
//   end_task()     last statement of a task body
//   joined()       the thread that waited for the tasks, after the wait
//
// Two addresses: tasks take up only what was published, not what other
// tasks of the same phase wrote, so races between concurrent tasks stay
// visible. Outside TSan builds every call is empty.
#pragma once

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace pltrack::handoff {

#if defined(__SANITIZE_THREAD__)
inline char start_point, join_point;
inline void publish() { __tsan_release(&start_point); }
inline void begin_task() { __tsan_acquire(&start_point); }
inline void end_task() { __tsan_release(&join_point); }
inline void joined() {
  __tsan_acquire(&join_point);
  __tsan_release(&start_point);  // what the tasks wrote goes on to the next phase
}
#else
inline void publish() {}
inline void begin_task() {}
inline void end_task() {}
inline void joined() {}
#endif

// The same edges for code an exception may leave: a task body that throws
// (its end_task) and a thread whose wait rethrows a task's exception (its
// joined), so that TSan sees the hand-over oneTBB makes on that path too.
struct TaskScope {
  TaskScope() { begin_task(); }
  ~TaskScope() { end_task(); }
  TaskScope(const TaskScope&) = delete;
  TaskScope& operator=(const TaskScope&) = delete;
};
struct JoinAtExit {
  JoinAtExit() = default;
  ~JoinAtExit() { joined(); }
  JoinAtExit(const JoinAtExit&) = delete;
  JoinAtExit& operator=(const JoinAtExit&) = delete;
};

}  // namespace pltrack::handoff
