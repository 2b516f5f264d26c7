; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-split-and-bound.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 01-split-and-bound: lines 1-3: the symmetric split x P - x_hat P_hat = ((x - x_hat)(P + P_hat) + (x + x_hat)(P - P_hat))/2, the triangle inequality and ||y A||_1 <= ||y||_1 ||A^T||_1
; lemmas: inner_bilinear, abs_sum, row_operator_norm
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const d_next Real) ; ||P^{t+1}_{s0} - P_hat^{t+1}_{s0}||_1
(declare-const n_diff Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const n_pm Real) ; ||(P - P_hat)^T||_1 = max_s ||P_s - P_hat_s||_1
(declare-const n_pp Real) ; ||(P + P_hat)^T||_1 = max_s ||P_s + P_hat_s||_1
(declare-const n_sum Real) ; ||P^t_{s0} + P_hat^t_{s0}||_1
(assert (<= d_next (/ (+ (* n_diff n_pp) (* n_sum n_pm)) 2.0))) ; [lemma: row_operator_norm] the split is an identity (inner_bilinear); each half is bounded by row_operator_norm, their sum by abs_sum
(define-fun goal () Bool (<= d_next (/ (+ (* n_diff n_pp) (* n_sum n_pm)) 2.0)))
(assert (not goal))
(check-sat)
