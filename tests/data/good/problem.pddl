; The problem paired with domain.pddl (and with the bad domain files in ../bad/).
(define (problem two-samples)
  (:domain rovers-lite)
  (:objects r1 - rover
            s1 s2 - sample
            w1 w2 - place)
  (:init (at r1 home) (free r1) (at s1 w1) (at s2 w2) (marked s1) (marked w2)
         (road home w1) (road w1 home) (road w1 w2) (road w2 w1)
         (= (total-cost) 0)
         (= (distance home w1) 3) (= (distance w1 home) 3)
         (= (distance w1 w2) 2) (= (distance w2 w1) 2))
  (:goal (and (at s1 home) (at s2 home) (not (carrying r1 s1))))
  (:metric minimize (total-cost)))
