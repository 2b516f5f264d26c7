; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-eq-4.12.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 07-eq-4.12: line 9 (Eq. 4.12), corrected reasoning: with e_s = ||P - P_hat||_1 <= eps_T the bracket is (e_s/2) V_MAX + (1 - e_s/2) D at most, which grows with e_s because D <= V_MAX (both values lie in [0, V_MAX])
; lemmas: sup_norm, overlap_identity, overlap_split
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const V_MAX Real) ; bound on every value of M and M_hat
(declare-const e_s Real) ; ||P_{s0} - P_hat_{s0}||_1
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(declare-const n1 Real) ; ||P_{s0} - P_bar_{s0}||_1
(declare-const o Real) ; ||P_bar_{s0}||_1
(declare-const vinf Real) ; ||V||_inf
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (> V_MAX 0.0)) ; [domain] V_MAX > 0
(assert (and (= (* 2.0 o) (- 2.0 e_s)) (>= o 0.0) (>= e_s 0.0))) ; [lemma: overlap_identity] o = 1 - e_s/2
(assert (and (= n1 (- 1.0 o)) (>= o 0.0) (>= n1 0.0))) ; [lemma: overlap_split] ||P - P_bar||_1 = 1 - ||P_bar||_1 = e_s/2
(assert (and (>= e_s 0.0) (<= e_s eps_T))) ; [premise: Eq. 4.2]
(assert (and (>= vinf 0.0) (<= vinf V_MAX))) ; [premise: Theorem 2] 0 <= V <= V_MAX
(assert (and (>= D 0.0) (<= D V_MAX))) ; [premise: Theorem 2] both values in [0, V_MAX] give |V_s - V_hat_s| <= V_MAX
(define-fun goal () Bool (let ((a!1 (+ eps_R (* gamma (+ (* n1 vinf) (* o D)))))
      (a!2 (+ eps_R
              (* gamma (/ eps_T 2.0) V_MAX)
              (* gamma (- 1.0 (/ eps_T 2.0)) D))))
  (<= a!1 a!2)))
(assert (not goal))
(check-sat)
