; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-induction.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 05-induction: conclusion: ||P^t_{s0} - P_hat^t_{s0}||_1 <= t eps_T for every t (induction: d_0 = 0, d_{t+1} <= d_t + eps_T)
; lemmas: induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (<= d (* t eps_T))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const d Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const d_next Real) ; ||P^{t+1}_{s0} - P_hat^{t+1}_{s0}||_1
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const t Real) ; the step t >= 0
(assert (<= d (* t eps_T))) ; [premise: induction hypothesis]
(assert (<= d_next (+ d eps_T))) ; [step: 04-corrected-transposed]
(assert (and (>= t 0.0) (>= eps_T 0.0))) ; [domain] t >= 0, eps_T >= 0
(define-fun goal () Bool (<= d_next (* (+ t 1.0) eps_T)))
(assert (not goal))
(check-sat)
