; expect 34 5:6 requirement ':numeric-fluents' is not supported
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips
     :numeric-fluents)
  (:predicates (p)))
