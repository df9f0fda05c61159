; expect 34 8:23 effect 'decrease'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:functions (fuel))
  (:action a :parameters ()
    :effect (and (p) (decrease (fuel) 1))))
