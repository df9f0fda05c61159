; expect 34 8:32 'increase' of 'fuel'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :action-costs)
  (:predicates (p))
  (:functions (fuel) (total-cost))
  (:action a :parameters ()
    :effect (and (p) (increase (fuel) 1))))
