; expect 34 8:46 arithmetic '+'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :action-costs)
  (:predicates (p))
  (:functions (total-cost) (c))
  (:action a :parameters ()
    :effect (and (p) (increase (total-cost) (+ (c) 1)))))
