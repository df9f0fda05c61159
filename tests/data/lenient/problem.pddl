; The problem to tests/data/lenient/domain.pddl, with '(not ...)' in ':init' and '- type'
; with no name before it, as Fast Downward reads them.
(define (problem two-cars)
  (:domain ferry-lenient)
  (:objects - place
            a b - place
            c1 c2 - car)
  (:init (ferry-at a) (free) (at c1 a) (at c2 a) (not (on c1)))
  (:goal (and (at c1 b) (at c2 b))))
