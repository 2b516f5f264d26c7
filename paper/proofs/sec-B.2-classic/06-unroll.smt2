; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-unroll.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 06-unroll: line 6 (induction from h = H, where both values are 0): the gap at step h is at most sum_{i=h}^{H-1} (eps_R + eps_T (H-i-1)/2)
; lemmas: induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (<= D0 S0)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D0 Real) ; ||V_h - V_hat_h||_inf
(declare-const D1 Real) ; ||V_{h+1} - V_hat_{h+1}||_inf
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const S0 Real) ; sum_{i=h}^{H-1} (eps_R + eps_T (H-i-1)/2)
(declare-const S1 Real) ; sum_{i=h+1}^{H-1} (eps_R + eps_T (H-i-1)/2)
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const h Real) ; the step, 0 <= h <= H - 1
(assert (let ((a!1 (/ (* eps_T (- (- H h) 1.0)) 2.0)))
  (<= D0 (+ eps_R a!1 D1)))) ; [step: 05-recursion]
(assert (<= D1 S1)) ; [premise: induction hypothesis at h + 1]
(assert (let ((a!1 (/ (* eps_T (- (- H h) 1.0)) 2.0)))
  (= S0 (+ eps_R a!1 S1)))) ; [definition: peeling the first term]
(define-fun goal () Bool (<= D0 S0))
(assert (not goal))
(check-sat)
