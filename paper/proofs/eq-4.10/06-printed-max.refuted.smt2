; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-printed-max.refuted.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 06-printed-max: line 6 >= line 7 as printed: sum_s M^t_{s0,s} ||P_bar_s||_1 >= ||M^t_{s0}||_1 max_s ||P_bar_s||_1 (two states suffice for a counterexample: a weighted sum is not above its largest value)
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const m1 Real) ; M^t_{s0,s1}
(declare-const m2 Real) ; M^t_{s0,s2}
(declare-const o1 Real) ; ||P_bar_{s1}||_1
(declare-const o2 Real) ; ||P_bar_{s2}||_1
(assert (and (>= m1 0.0) (>= m2 0.0) (<= (+ m1 m2) 1.0))) ; [domain] overlap masses
(assert (and (>= o1 0.0) (<= o1 1.0) (>= o2 0.0) (<= o2 1.0))) ; [domain] row overlaps lie in [0, 1]
(define-fun goal () Bool (>= (+ (* m1 o1) (* m2 o2)) (* (+ m1 m2) (ite (>= o1 o2) o1 o2))))
(assert (not goal))
(check-sat)
(get-model)
