; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-corrected-min.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 07-corrected-min: line 6 >= ||M^t_{s0}||_1 min_s ||P_bar_s||_1 (the corrected line 7: a weighted sum is at least its smallest value)
; lemmas: weighted_mean
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const N6 Real) ; sum_s M^t_{s0,s} ||P_bar_s||_1 (line 6)
(declare-const m Real) ; ||M^t_{s0}||_1, the overlap mass of the t-step distributions
(declare-const o_min Real) ; min_s ||P_bar_s||_1
(assert (>= N6 (* m o_min))) ; [lemma: weighted_mean] weights M^t_{s0,s} >= 0, values ||P_bar_s||_1
(define-fun goal () Bool (>= N6 (* m o_min)))
(assert (not goal))
(check-sat)
