; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-corrected-transposed.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 04-corrected-transposed: line 4 with the transpose (as line 3 has it): ||(P - P_hat)^T||_1 = max_s ||P_s - P_hat_s||_1 <= eps_T
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const d Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const d_next Real) ; ||P^{t+1}_{s0} - P_hat^{t+1}_{s0}||_1
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const n_diff Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const n_pm Real) ; ||(P - P_hat)^T||_1 = max_s ||P_s - P_hat_s||_1
(declare-const n_pp Real) ; ||(P + P_hat)^T||_1 = max_s ||P_s + P_hat_s||_1
(declare-const n_sum Real) ; ||P^t_{s0} + P_hat^t_{s0}||_1
(assert (<= n_pm eps_T)) ; [premise: Eq. 4.2] max over rows of the row L1 distance
(assert (<= d_next (/ (+ (* n_diff n_pp) (* n_sum n_pm)) 2.0))) ; [step: 01-split-and-bound]
(assert (= (/ (+ (* n_diff n_pp) (* n_sum n_pm)) 2.0) (+ d n_pm))) ; [step: 02-masses]
(define-fun goal () Bool (<= d_next (+ d eps_T)))
(assert (not goal))
(check-sat)
