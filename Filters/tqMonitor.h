/**
 * @file tqMonitor.h
 * @brief Progress and abort for the long steps of the method.
 *
 * A step calls Monitor::Continue with the fraction of its work done (0..1) every so often; when
 * it returns false the step stops early, leaving a valid partial result (for example fewer
 * pairs), which the caller is expected to discard. StepRange hands a step a monitor of its own
 * whose 0..1 is a range of its caller's.
 */
#ifndef tqMonitor_h
#define tqMonitor_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "vtkType.h"                // for vtkIdType

namespace tritoquad
{

class TRITOQUADFILTERS_EXPORT Monitor
{
public:
  virtual ~Monitor() = default;
  virtual bool Continue(double fraction) = 0;
};

/// Reports on every 16384th item i of n; false when the monitor asks to stop.
inline bool KeepGoing(Monitor* monitor, vtkIdType i, vtkIdType n)
{
  return !monitor || (i & 0x3FFF) != 0 || monitor->Continue(n > 0 ? double(i) / double(n) : 1.0);
}

/// A step's reports to its monitor (which may be null): once the monitor asked to stop, every
/// later report says so without asking again.
class ProgressReport
{
public:
  explicit ProgressReport(Monitor* monitor)
    : Progress(monitor)
  {
  }
  /// Report fraction (0..1) of the step; false when the caller asked to stop.
  bool operator()(double fraction)
  {
    this->Stopped = this->Stopped || (this->Progress && !this->Progress->Continue(fraction));
    return !this->Stopped;
  }
  Monitor* GetMonitor() const { return this->Progress; }

private:
  Monitor* Progress;
  bool Stopped = false;
};

/// A step's progress 0..1 mapped onto [begin, end] of the parent's (which may be null).
class StepRange : public Monitor
{
public:
  StepRange(Monitor* parent, double begin, double end)
    : Parent(parent)
    , Begin(begin)
    , End(end)
  {
  }
  bool Continue(double fraction) override
  {
    return !this->Parent ||
      this->Parent->Continue(this->Begin + fraction * (this->End - this->Begin));
  }
  /// Null when there is no parent, so that steps skip their reports altogether.
  Monitor* Get() { return this->Parent ? this : nullptr; }

private:
  Monitor* Parent;
  double Begin, End;
};

} // namespace tritoquad

#endif
